"""Which probed loci each figure of thesis chapter 4 compares (figs 4.4–4.6, 4.9, 4.10;
:mod:`balldem.experiments.chapter4`): keys (packing, D′ or None, μ) of the locus probes."""

#: the D′ = 2/3 limit of 4.26, the low end of the body-centred tetragonal family (printed "0.6" in the
#: thesis; spec README)
D23 = 2.0 / 3.0

FIGURES = {
    "4.4": [("fcc", None, 0.3), ("bcc", None, 0.3), ("bct", D23, 0.3)],
    "4.5": [("fcc", None, mu) for mu in (0.0, 0.1, 0.3, 0.5)] + [("bcc", None, mu) for mu in (0.1, 0.3, 0.5)],
    "4.6": [("fcc", None, 0.3), ("bct", 1.5, 0.3), ("bct", 1.2, 0.3), ("bcc", None, 0.3), ("bct", 0.8, 0.3),
            ("bct", D23, 0.3)],
    "4.9": [("fcc", None, 0.3)],
    "4.10": [("fcc", None, 0.3), ("bcc", None, 0.3), ("bct", D23, 0.3)],
    # not a figure of the thesis: the close-packed hexagonal array, no locus in ch. 4 (only Dantu's 3.30 on ω = 0)
    "cph": [("cph", None, 0.3)],
}
