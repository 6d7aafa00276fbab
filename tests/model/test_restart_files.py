"""Restart files are checked field by field (issue 9): any malformed file gives a
RestartError with a message; a mutation that leaves a sound file loads a model that
passes the same checks.

A hypothesis test mutates good restart files — at the byte level (truncate, flip
bytes, append) and at the level of their content (drop or retype keys, change shapes,
set values to NaN, infinities, negatives, out-of-range indices) — and loads each one
through both routes: ``Model.load`` (read_checkpoint + from_state_dict, what the
deck's RESTART does too) and ``Model.from_state_dict`` on the content directly."""

import copy
import io
import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from balldem import BallDemError, Model, RestartError
from balldem.model.checkpoint import FORMAT, FORMAT_VERSION, read_checkpoint
from balldem.model.serialize import check_state

#: examples of each property test in the default suite
EXAMPLES = 400


def sample_models():
    """Two sound states: a consolidated packing between platens (boundary side arrays,
    walls, contacts with forces), and one whose lists are stale (discs created after
    the last cycle)."""
    m = Model(20.0, 20.0, max_discs=60, max_walls=6, threads=2)
    m.set_type(1, radius=1.0, density=1000.0, normal_stiffness=1.5e6, shear_stiffness=1.5e6, friction=0.3)
    m.set_type(2, normal_stiffness=1.5e6, shear_stiffness=1.5e6)
    m.set_damping(0.5, 0.5, 0, 1)
    m.form_packing(4, 5, 1, x0=3.0, y0=3.0)
    m.constrain_horizontally([1, 4, 5, 7, 8, 11, 12, 14, 15, 18])
    m.constrain_vertically([1, 2, 3, 4, 15, 16, 17, 18])
    m.set_boundary_stress(4000.0, 4000.0)
    m.cycle(60)
    m.introduce_platens(4000.0, [1, 4, 18, 15], 2)
    m.alter_wall("BOT", vy=0.005)
    m.apply_force(3, fx=1.0)
    m.set_gravity(0.0, -0.5)
    m.cycle(40)
    stale = Model.from_state_dict(m.state_dict())
    stale.create_disc(17.0, 17.0, 1)
    return m, stale


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    out = []
    for k, m in enumerate(sample_models()):
        path = tmp_path_factory.mktemp("good") / f"restart{k}.npz"
        m.save(path)
        out.append((path.read_bytes(), m.state_dict()))
    return out


def read_content(data):
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        header = json.loads(bytes(z["header"]).decode())
        arrays = {k: z[k] for k in z.files if k != "header"}
    return header, arrays


def write_content(header, arrays, header_bytes=None):
    buf = io.BytesIO()
    raw = json.dumps(header).encode() if header_bytes is None else header_bytes
    np.savez(buf, header=np.frombuffer(raw, np.uint8), **arrays)
    return buf.getvalue()


# ------------------------------------------------------------------ mutations
ODD_VALUES = [None, True, -1, 0, 1, 2 ** 40, -2 ** 40, 1.5, -1.5, math.nan, math.inf, -math.inf, "", "x",
              [], [1], {}, {"a": 1}]


def paths_of(obj, prefix=()):
    """Every key path into nested dicts and lists."""
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from paths_of(v, prefix + (k,))
    elif isinstance(obj, list):
        for k, v in enumerate(obj):
            yield from paths_of(v, prefix + (k,))


def set_path(obj, path, value, delete=False):
    for k in path[:-1]:
        obj = obj[k]
    if delete:
        del obj[path[-1]]
    else:
        obj[path[-1]] = value


@st.composite
def content_mutation(draw, header, arrays):
    """A mutated (header, arrays) pair: one or two mutations of the kinds above."""
    header, arrays = copy.deepcopy(header), dict(arrays)
    for _ in range(draw(st.integers(1, 2))):
        kind = draw(st.sampled_from(["meta_value", "meta_drop", "array_drop", "array_type", "array_shape",
                                     "array_value", "header_kind"]))
        if kind in ("meta_value", "meta_drop"):
            if not (isinstance(header, dict) and isinstance(header.get("model"), dict)):
                continue
            paths = [p for p in paths_of(header["model"]) if p]
            path = ("model",) + draw(st.sampled_from(paths))
            if kind == "meta_drop" and not isinstance(path[-1], int):
                set_path(header, path, None, delete=True)
            else:
                set_path(header, path, draw(st.sampled_from(ODD_VALUES)))
        elif kind == "header_kind":
            choice = draw(st.sampled_from(["list", "no_model", "version", "format", "model_list", "extra_list"]))
            if choice == "list":
                header = [header]
            elif isinstance(header, dict):
                if choice == "no_model":
                    header.pop("model", None)
                elif choice == "version":
                    header["format_version"] = draw(st.sampled_from([FORMAT_VERSION - 1, FORMAT_VERSION + 1, "2", None]))
                elif choice == "format":
                    header["format"] = "something else"
                elif choice == "model_list":
                    header["model"] = [1, 2, 3]
                else:
                    header["extra"] = [1, 2]
        else:
            key = draw(st.sampled_from(sorted(arrays)))
            a = arrays[key]
            if kind == "array_drop":
                arrays.pop(key)
            elif kind == "array_type":
                dtype = draw(st.sampled_from(["f4", "f8", "i4", "i8", "u1", "U3", "bool", "c16"]))
                arrays[key] = a.astype(dtype)
            elif kind == "array_shape":
                how = draw(st.sampled_from(["shorter", "longer", "flat", "scalar", "transpose"]))
                flat = a.reshape(-1)
                if how == "shorter":
                    arrays[key] = a[..., :-1] if a.ndim and a.shape[-1] else a.reshape(-1)[:0]
                elif how == "longer":
                    arrays[key] = np.concatenate([a, a[..., :1]], axis=-1) if a.ndim and a.shape[-1] else \
                        np.zeros(a.shape[:-1] + (1,), a.dtype) if a.ndim else a.reshape(1)
                elif how == "flat":
                    arrays[key] = flat
                elif how == "scalar":
                    arrays[key] = np.asarray(flat[0] if flat.size else 0, a.dtype)
                else:
                    arrays[key] = a.T.copy()
            elif a.size and a.dtype.kind in "fiu":  # array_value
                a = a.copy()
                k = draw(st.integers(0, a.size - 1))
                if a.dtype.kind == "f":
                    a.reshape(-1)[k] = draw(st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 0.0, -1e300, 1e300]))
                else:
                    info = np.iinfo(a.dtype)
                    values = [info.max, info.min, min(10 ** 6, info.max), 0, 7] + ([-1] if info.min < 0 else [])
                    a.reshape(-1)[k] = draw(st.sampled_from(values))
                arrays[key] = a
    return header, arrays


@st.composite
def byte_mutation(draw, data):
    kind = draw(st.sampled_from(["truncate", "flip", "append", "empty"]))
    if kind == "empty":
        return b""
    if kind == "truncate":
        return data[:draw(st.integers(0, len(data) - 1))]
    if kind == "append":
        return data + draw(st.binary(min_size=1, max_size=64))
    out = bytearray(data)
    for _ in range(draw(st.integers(1, 6))):
        k = draw(st.integers(0, len(out) - 1))
        out[k] ^= draw(st.integers(1, 255))
    return bytes(out)


# ------------------------------------------------------------------ the checks
def load_or_refuse(path, stats):
    """Load ``path``: a RestartError, or a model that passes check_state and cycles
    (or stops with a balldem error).  Anything else is a failure."""
    try:
        m = Model.load(path)
    except RestartError as exc:
        assert str(exc).startswith(str(path)), exc  # the message names the file
        stats["refused"] += 1
        return
    stats["loaded"] += 1
    check_state(m.state_dict())
    try:
        m.cycle(2, progress=False)
    except BallDemError:
        pass


def from_content_or_refuse(header, arrays, stats):
    state = ({k[2:]: v for k, v in arrays.items() if k.startswith("a_")},
             header.get("model") if isinstance(header, dict) else header)
    try:
        m = Model.from_state_dict(state)
    except RestartError:
        stats["refused"] += 1
        return
    stats["loaded"] += 1
    check_state(m.state_dict())


def run_mutations(good, tmp_path, strategy_of, check):
    stats = {"examples": 0, "refused": 0, "loaded": 0}

    @settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                          HealthCheck.function_scoped_fixture])
    @given(st.data())
    def property_(data):
        stats["examples"] += 1
        raw, _ = good[data.draw(st.integers(0, len(good) - 1))]
        check(data.draw(strategy_of(raw)), tmp_path, stats)

    property_()
    return stats


def test_byte_mutations_refused_cleanly(good, tmp_path):
    def check(data, tmp, stats):
        path = tmp / "mutated.npz"
        path.write_bytes(data)
        load_or_refuse(path, stats)

    stats = run_mutations(good, tmp_path, byte_mutation, check)
    print(f"\nrestart files, byte mutations: {stats['examples']} examples, {stats['refused']} refused "
          f"with RestartError, {stats['loaded']} loaded (harmless mutations) and passed the checks")
    assert stats["examples"] >= EXAMPLES and stats["refused"] > 0


def test_content_mutations_refused_cleanly(good, tmp_path):
    def strategy(raw):
        return content_mutation(*read_content(raw))

    def check(mutated, tmp, stats):
        header, arrays = mutated
        path = tmp / "mutated.npz"
        path.write_bytes(write_content(header, arrays))
        load_or_refuse(path, stats)
        from_content_or_refuse(header, arrays, stats)

    stats = run_mutations(good, tmp_path, strategy, check)
    print(f"\nrestart files, content mutations: {stats['examples']} examples (each loaded two ways), "
          f"{stats['refused']} refusals with RestartError, {stats['loaded']} loads that passed the checks")
    assert stats["examples"] >= EXAMPLES and stats["refused"] > stats["examples"]


def test_good_files_load_and_pass_the_checks(good, tmp_path):
    for k, (raw, state) in enumerate(good):
        path = tmp_path / f"g{k}.npz"
        path.write_bytes(raw)
        arrays, meta, _ = read_checkpoint(path)
        check_state((arrays, meta))
        m = Model.load(path)
        check_state(m.state_dict())
        m.cycle(5)


# ------------------------------------------------------------------ the cases of issue 9
def variant(good, tmp_path, change, index=0):
    header, arrays = read_content(good[index][0])
    out = change(header, arrays)
    if out is not None:
        header = out
    path = tmp_path / "case.npz"
    path.write_bytes(write_content(header, arrays))
    return path


@pytest.mark.parametrize("name,change,match", [
    ("header without model", lambda h, a: h.pop("model") and None, "no model state"),
    ("header that is a list", lambda h, a: [h], "header is a list"),
    ("order index out of range", lambda h, a: a["a_discs_order"].__setitem__(0, 10 ** 6),
     "discs_order holds the index 1000000"),
    ("order not a permutation", lambda h, a: a["a_discs_order"].__setitem__(1, a["a_discs_order"][0]),
     "discs_order must be a permutation"),
    ("wall names shorter than the wall count", lambda h, a: h["model"]["walls"]["names"].pop() and None,
     "walls"),
    ("negative radius", lambda h, a: a["a_discs_D"].__setitem__((12, 3), -1.0), "radius row must be positive"),
    ("NaN position", lambda h, a: a["a_discs_D"].__setitem__((0, 0), math.nan), "discs_D holds a non-finite"),
    ("negative density of a type", lambda h, a: h["model"]["types"]["1"].__setitem__("density", -5.0),
     r"types\[1\].density must be positive"),
    ("zero stiffness of a type", lambda h, a: h["model"]["types"]["2"].__setitem__("normal_stiffness", 0.0),
     r"types\[2\].normal_stiffness must be positive"),
    ("pair index out of range", lambda h, a: a["a_contacts_pj"].__setitem__(-1, 500), "contacts_pj holds the index"),
    ("wall contact of no wall", lambda h, a: a["a_contacts_wall_index"].__setitem__(0, 9),
     "contacts_wall_index holds the index 9"),
    ("platen beyond the walls", lambda h, a: h["model"]["boundary"].__setitem__("platens", [0, 7]),
     r"boundary.platens\[1\] must be at most"),
    ("fraction above 1", lambda h, a: h["model"].__setitem__("fraction", 2.0), "fraction must not exceed 1"),
    ("format version", lambda h, a: h.__setitem__("format_version", FORMAT_VERSION + 1), "format version"),
    ("steps retyped", lambda h, a: h["model"].__setitem__("steps", 5.5), "steps must be an integer"),
    ("missing array", lambda h, a: (a.pop("a_boundary_stress"), None)[1], "boundary_stress is missing"),
])
def test_malformed_restart_refused_with_a_message(good, tmp_path, name, change, match):
    path = variant(good, tmp_path, change)
    with pytest.raises(RestartError, match=match):
        Model.load(path)


def test_empty_file_refused(tmp_path):
    path = tmp_path / "restart.npz"
    path.write_bytes(b"")
    with pytest.raises(RestartError, match="empty file"):
        Model.load(path)


def test_from_state_dict_checks_too(good):
    arrays, meta = copy.deepcopy(good[0][1])
    arrays["discs_D"][12, 0] = -2.0
    with pytest.raises(RestartError, match="radius row must be positive"):
        Model.from_state_dict((arrays, meta))
    assert FORMAT == "balldem-checkpoint"
