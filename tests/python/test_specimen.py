"""asphaltdem.Specimen (specimen.h): generation against the def, reproducibility, HDF5 round
trip, bad input, sections, adding to a world, compaction; the struct mirrors' layouts."""
import ctypes
import os
import shutil
import subprocess

import numpy as np
import pytest

import asphaltdem
from asphaltdem import specimen as SP
from asphaltdem._lib import lib

from conftest import INCLUDE_DIR

# A small box (as tests/specimen/test_specimen.c's test_add_to_world): a fraction of a second.
SMALL = dict(mould="box", mould_size=(0.03, 0.03, 0.025), pebble_max=8)
ADEM_DEF_VERSION = 0x41440001


@pytest.fixture(scope="module")
def spec():
    s = asphaltdem.Specimen.generate(**SMALL)
    yield s
    s.close()


def test_def_defaults_and_overrides():
    d = SP.default_def()
    assert d.version == ADEM_DEF_VERSION
    assert d.n_sieves == 10 and d.mould == SP.MOULDS["slab"]
    assert d.coarse_limit == pytest.approx(2.36e-3) and d.air_voids_pct == 4.0
    assert d.mastic_radius == 1e-3 and d.seed == 1 and d.clump_resolution == 32
    d = SP.default_def(seed=7, packing="loose", air_voids_pct=5)
    assert d.seed == 7 and d.packing == 2 and d.air_voids_pct == 5.0
    with pytest.raises(TypeError, match="no_such_field"):
        asphaltdem.Specimen.generate(no_such_field=1)
    with pytest.raises(TypeError, match="version"):
        SP.default_def(version=1)
    with pytest.raises(TypeError, match="bogus"):
        SP.default_compact_def(bogus=2)
    c = SP.default_compact_def(max_steps=10)
    assert c.version == ADEM_DEF_VERSION and c.max_steps == 10 and c.gravity == 9.81


@pytest.mark.parametrize("cls,fn", [(SP.SpecimenDef, "adem_specimen_def_init"),
                                    (SP.CompactDef, "adem_compact_def_init"),
                                    (SP.PlaneSectionDef, "adem_plane_section_def_init")])
def test_def_init_writes_exactly_the_struct(cls, fn):
    guard = 64
    size = ctypes.sizeof(cls)
    buf = (ctypes.c_ubyte * (size + guard))(*([0xAB] * (size + guard)))
    getattr(lib, fn)(ctypes.cast(buf, ctypes.POINTER(cls)))
    assert bytes(buf[size:]) == b"\xab" * guard, "C wrote past the ctypes struct"
    assert cls.from_buffer(buf).version == ADEM_DEF_VERSION


def test_stats_against_def(spec):
    st = spec.stats()
    c = spec.counts
    assert c["aggregates"] > 0 and c["pebbles"] >= c["aggregates"] and c["mastic"] > 0
    assert st["aggregates"] == c["aggregates"] and st["pebbles"] == c["pebbles"]
    assert st["mastic_balls"] == c["mastic"] and st["bonds"] == c["bonds"]
    assert st["bonds"] == st["bonds_mastic_mastic"] + st["bonds_mastic_aggregate"]
    assert st["n_sieves"] == 10 and st["sieve_size"].shape == (10,)
    assert st["air_voids_target_pct"] == 4.0
    # true air voids at the target, or every site kept where more than it is unreached (the
    # pockets at the walls of this small box); one cell is 0.03 % of it
    assert abs(st["air_voids_true_pct"] - max(4.0, st["air_voids_unreached_pct"])) <= 0.5
    assert 0 < st["air_voids_true_se_pct"] < 0.1
    assert st["max_polyhedron_penetration"] <= 5e-5 + 1e-12
    assert st["mould_volume"] == pytest.approx(0.03 * 0.03 * 0.025, rel=1e-12)
    total = st["aggregate_fraction"] + st["mastic_fraction"] + st["air_voids_pct"] / 100
    assert total == pytest.approx(1.0, abs=1e-9)
    assert 1 <= st["pebbles_per_aggregate_min"] <= st["pebbles_per_aggregate_max"] <= 8
    assert st["max_aggregate_overlap"] <= 1e-9
    assert spec.mastic_radius == 1e-3 and not spec.is_loose
    lo, hi = spec.bounds()
    np.testing.assert_allclose(hi - lo, [0.03, 0.03, 0.025])
    assert spec.definition()["mould_size"] == (0.03, 0.03, 0.025)


def test_geometry_arrays(spec):
    c = spec.counts
    pos, r, agg = spec.pebbles()
    assert pos.shape == (c["pebbles"], 3) and r.shape == (c["pebbles"],)
    assert agg.dtype == np.int64 and agg[0] == 0 and agg[-1] == c["aggregates"] - 1
    assert np.all(np.diff(agg) >= 0) and np.all(r > 0)
    off = spec.pebble_offsets()
    assert off[0] == 0 and off[-1] == c["pebbles"]
    np.testing.assert_array_equal(np.repeat(np.arange(c["aggregates"]), np.diff(off)), agg)
    m = spec.mastic()
    assert m.shape == (c["mastic"], 3)
    lo, hi = spec.bounds()
    assert np.all(m >= lo) and np.all(m <= hi)
    b = spec.bonds()
    assert b["body"].shape == (c["bonds"], 2) and b["type"].shape == (c["bonds"],)
    assert np.all(b["body"][:, 0] < b["body"][:, 1])
    agg_side = b["body"][:, 0] < c["aggregates"]
    np.testing.assert_array_equal(b["type"], agg_side.astype(np.int32))
    assert np.all(b["pebble"][:, 1] == -1)
    info = spec.aggregate(0)
    assert info["first_pebble"] == 0 and info["n_pebbles"] == off[1]
    v, f = spec.aggregate_shape(0)
    assert v.shape == (info["n_vertices"], 3) and f.shape == (info["n_faces"], 3)
    assert f.min() >= 0 and f.max() < info["n_vertices"]
    with pytest.raises(asphaltdem.Error) as e:
        spec.aggregate(c["aggregates"])
    assert e.value.name == "ADEM_ERR_RANGE"


def test_same_seed_same_specimen(spec):
    with asphaltdem.Specimen.generate(**SMALL) as again:
        for a, b in zip(spec.pebbles(), again.pebbles()):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(spec.mastic(), again.mastic())
    with asphaltdem.Specimen.generate(seed=2, **SMALL) as other:
        p1, p2 = spec.pebbles()[0], other.pebbles()[0]
        assert p1.shape != p2.shape or not np.array_equal(p1, p2)


def test_save_load_round_trip(spec, tmp_path):
    path = tmp_path / "spec.h5"
    spec.save(path)
    assert os.path.exists(path) and not os.path.exists(str(path) + ".tmp")
    with asphaltdem.Specimen.load(str(path)) as back:
        assert back.counts == spec.counts
        for a, b in zip(spec.pebbles(), back.pebbles()):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(spec.mastic(), back.mastic())
        b1, b2 = spec.bonds(), back.bonds()
        for k in b1:
            np.testing.assert_array_equal(b1[k], b2[k])
        assert back.stats()["air_voids_pct"] == spec.stats()["air_voids_pct"]
    with pytest.raises(asphaltdem.Error) as e:
        asphaltdem.Specimen.load(tmp_path / "missing.h5")
    assert e.value.name == "ADEM_ERR_IO"


def test_bad_def_raises_with_the_library_message():
    with pytest.raises(asphaltdem.Error) as e:
        asphaltdem.Specimen.generate(mould="box", mould_size=(0.04, 0.04, 0.03),
                                     air_voids_pct=100)
    assert e.value.name == "ADEM_ERR_INVALID"
    assert "air_voids_pct = 100" in e.value.message
    with pytest.raises(asphaltdem.Error) as e:
        asphaltdem.Specimen.generate(mould="box", mould_size=(0.04, 0.04, 0.03),
                                     mastic_radius=float("nan"))
    assert "mastic_radius = nan" in e.value.message
    with pytest.raises(ValueError, match="mould"):
        asphaltdem.Specimen.generate(mould="sphere")


def test_add_to_world(spec):
    st = spec.stats()
    c = spec.counts
    with asphaltdem.World(hi=(0.05, 0.05, 0.05)) as w:
        ma = w.add_material(st["aggregate_clump_density"])
        mm = w.add_material(st["mastic_ball_density"])
        with pytest.raises(asphaltdem.Error) as e:
            spec.add_to_world(w, 7, mm)
        assert e.value.name == "ADEM_ERR_RANGE" and "aggregate_material 7" in e.value.message
        assert w.body_count == 0
        # the bonds need Burger's models: refused without them, nothing added
        with pytest.raises(asphaltdem.Error) as e:
            spec.add_to_world(w, ma, mm)
        assert e.value.name == "ADEM_ERR_STATE" and "Burger's model" in e.value.message
        assert w.body_count == 0
        w.set_contact_model(mm, mm, asphaltdem.BurgersModel())
        w.set_contact_model(mm, ma, asphaltdem.BurgersModel())
        assert w.contact_law(ma, mm) == "burgers"
        first = spec.add_to_world(w, ma, mm)
        assert first == 0
        # every bond of the specimen, once
        assert w.bond_counts() == (spec.counts["bonds"], 0)
        conn = spec.connectivity()
        assert conn["mastic_balls"] == c["mastic"] and conn["aggregates"] == c["aggregates"]
        assert 0 < conn["largest_cluster_fraction"] <= conn["joint_cluster_fraction"] <= 1
        assert w.body_count == c["aggregates"] + c["mastic"]
        assert w.sphere_count == c["pebbles"] + c["mastic"]
        ids = spec.world_ids()
        np.testing.assert_array_equal(ids, np.arange(w.body_count))
        bi = w.body_info(first)
        assert bi["kind"] == "clump" and bi["material"] == ma
        off = spec.pebble_offsets()
        assert bi["n_spheres"] == off[1] - off[0]
        bi = w.body_info(first + c["aggregates"])
        assert bi["kind"] == "ball" and bi["material"] == mm and bi["n_spheres"] == 1


def test_section(spec):
    lo, hi = spec.bounds()
    mid = (lo + hi) / 2
    with spec.section(mid, (0, 0, 1), 0.004) as sec:
        info = sec.section_info()
        assert info["is_section"] == 1 and info["cut_axis"] == 2
        assert info["thickness"] == 0.004
        np.testing.assert_allclose(info["point"], mid)
        m = sec.mastic()
        assert 0 < m.shape[0] < spec.counts["mastic"]
        assert np.all(np.abs(m[:, 2] - mid[2]) <= 0.002 + 1e-12)
    assert spec.section_info()["is_section"] == 0


def test_slice(spec):
    lo, hi = spec.bounds()
    mid = 0.5 * (lo[1] + hi[1])
    with spec.slice(thickness=0.008) as sl:
        slo, shi = sl.bounds()
        assert slo[1] == pytest.approx(mid - 0.004) and shi[1] == pytest.approx(mid + 0.004)
        st = sl.slice_stats()
        assert st["thickness"] == 0.008 and st["normal_axis"] == 1
        assert st["aggregates_whole"] + st["aggregates_cut"] == sl.counts["aggregates"]
        assert st["aggregate_fraction"] + st["chip_fraction"] == \
            pytest.approx(st["aggregate_fraction_cut"], rel=1e-9)
        m = sl.mastic()
        r = sl.mastic_radius
        assert np.all(m[:, 1] - r >= slo[1] - 1e-12) and np.all(m[:, 1] + r <= shi[1] + 1e-12)
    with pytest.raises(asphaltdem.Error, match="thickness"):
        spec.slice(thickness=-1.0)
    with pytest.raises(asphaltdem.Error, match="adem_specimen_slice_stats_get"):
        spec.slice_stats()


def test_plane_section(spec, tmp_path):
    lo, hi = spec.bounds()
    mid = 0.5 * (lo[1] + hi[1])
    # 20 %: above the part of this small section that no 1 mm ball reaches (checked below)
    with spec.plane_section(air_voids_pct=20.0, threads=1) as p:
        st = p.plane_section_stats()
        info = p.section_info()
        assert info["is_section"] == 1 and info["cut_axis"] == 1
        assert info["thickness"] == 2 * spec.definition()["mastic_radius"]
        # every sphere centred in the plane, exactly
        assert np.all(p.mastic()[:, 1] == mid) and np.all(p.pebbles()[0][:, 1] == mid)
        c = p.counts
        assert st["aggregates"] == c["aggregates"] and st["mastic_balls"] == c["mastic"]
        assert st["cluster_mastic_fraction"] >= 0.99
        assert st["cluster_aggregates"] == st["aggregates"]
        assert st["air_voids_unreached_pct"] < 20.0
        assert abs(st["air_voids_true_pct"] - 20.0) <= 0.5  # the creation's tolerance
        assert st["air_voids_pct"] <= st["air_voids_true_pct"] + 1e-9
        assert abs(st["top_gap"]) <= 1e-12 and abs(st["bottom_gap"]) <= 1e-12
        poly = p.section_polygon(0)
        assert poly.shape[0] >= 3 and poly.shape[1] == 3 and np.all(poly[:, 1] == mid)
        path = tmp_path / "plane.h5"
        p.save(path)
        with asphaltdem.Specimen.load(path) as q:
            # the file keeps the deleted sites: every statistic comes back, the true
            # measure included
            sq = q.plane_section_stats()
            assert not np.isnan(sq["air_voids_true_pct"])
            for k in st:
                assert np.all((sq[k] == st[k]) | (np.isnan(sq[k]) & np.isnan(st[k]))), k
    with pytest.raises(asphaltdem.Error, match="normal_axis = 5"):
        spec.plane_section(normal_axis=5)
    with pytest.raises(asphaltdem.Error, match="not a plane section"):
        spec.plane_section_stats()


def test_compact_loose_specimen():
    with asphaltdem.Specimen.generate(mould="box", mould_size=(0.024, 0.024, 0.02),
                                      packing="loose", loose_height_factor=1.3,
                                      pebble_max=6) as s:
        assert s.is_loose and s.counts["mastic"] == 0
        s.compact()
        assert not s.is_loose and s.counts["mastic"] > 0
        assert s.stats()["compaction_steps"] > 0


def test_closed_specimen():
    s = asphaltdem.Specimen.generate(**SMALL)
    s.close()
    s.close()
    assert s.closed
    with pytest.raises(asphaltdem.ClosedError):
        s.counts
    with pytest.raises(TypeError):
        asphaltdem.Specimen()


def _compiler():
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


@pytest.mark.skipif(_compiler() is None, reason="no C compiler to read the C layout")
@pytest.mark.skipif(not os.path.isdir(INCLUDE_DIR), reason="headers not found")
def test_offsets_match_the_c_compiler(tmp_path):
    (tmp_path / "asphaltdem").mkdir()
    n = asphaltdem.library_version_number
    (tmp_path / "asphaltdem" / "version.h").write_text(
        "#define ADEM_VERSION_MAJOR %d\n#define ADEM_VERSION_MINOR %d\n"
        "#define ADEM_VERSION_PATCH %d\n#define ADEM_VERSION_STRING \"x\"\n"
        % (n // 10000, n // 100 % 100, n % 100))
    lines = ["#include <stdio.h>", "#include <stddef.h>", "#include <asphaltdem/specimen.h>",
             "int main(void) {"]
    expected = []
    for cls, cname in SP.C_NAMES.items():
        lines.append('printf("%%s sizeof %%zu\\n", "%s", sizeof(%s));' % (cname, cname))
        expected.append("%s sizeof %d" % (cname, ctypes.sizeof(cls)))
        for name, _t in cls._fields_:
            desc = getattr(cls, name)
            lines.append('printf("%%s.%%s %%zu %%zu\\n", "%s", "%s", offsetof(%s, %s), '
                         'sizeof(((%s *)0)->%s));' % (cname, name, cname, name, cname, name))
            expected.append("%s.%s %d %d" % (cname, name, desc.offset, desc.size))
    lines += ["return 0; }"]
    src = tmp_path / "layout.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "layout"
    subprocess.run([_compiler(), "-std=c11", "-I", str(tmp_path), "-I", INCLUDE_DIR,
                    str(src), "-o", str(exe)], check=True, capture_output=True)
    got = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    assert got.split("\n")[:-1] == expected


def test_aperture():
    # a box a >= b >= c passes min(b, (b + c) / sqrt 2): both regimes, turned arbitrarily
    # (the search's last step, 1e-4 rad, leaves at most 2e-4 relative above the optimum)
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    for a, b, c in ((3e-3, 2e-3, 1e-3), (3e-3, 2e-3, 0.5e-3)):
        corners = np.array([[x, y, z] for x in (-a / 2, a / 2) for y in (-b / 2, b / 2)
                            for z in (-c / 2, c / 2)]) @ q.T
        size, n = asphaltdem.specimen.aperture(corners)
        want = min(b, (b + c) / np.sqrt(2))
        assert want * (1 - 1e-12) <= size <= want * (1 + 2e-4)
        assert abs(np.linalg.norm(n) - 1) < 1e-12
    with pytest.raises(asphaltdem.Error, match="n_points = 0"):
        asphaltdem.specimen.aperture(np.zeros((0, 3)))
