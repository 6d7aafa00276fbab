"""Reading the numbers of the chapter-4 series' results.json back."""


def num(v):
    """A number from results.json (non-finite ones are stored as strings)."""
    return float(v) if isinstance(v, (int, float, str)) and not isinstance(v, bool) else float("nan")
