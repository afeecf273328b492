"""Claims about the sampler, checked on the chirality-only table (fast) and, where it exists, on the
real configuration table."""

import os

import numpy as np
import pytest
from scipy.special import erf

from pinsym.sampling import sampler, tiling, uniform
from pinsym.sampling.sampler import chirality_table, sample, sample_command, tiling_from_table

REAL_TABLE = tiling.DEFAULT_TABLE
HAS_REAL = os.path.isfile(REAL_TABLE)


@pytest.fixture(scope="module")
def chir():
    return tiling_from_table(chirality_table())


FIXED = ["centroid", "fixed-point", "vertex"]


def gaussian_integral(sigma=0.15):
    one = sigma * np.sqrt(2 * np.pi) * erf(0.5 / (sigma * np.sqrt(2)))
    return one**2


class TestCounts:
    @pytest.mark.parametrize("n", [1, 2, 3, 10, 97, 1000, 4096, 12345])
    def test_uniform_gives_exactly_n_points_in_the_square(self, chir, n):
        pts = sample(n, seed=n, table=chir, placement="centroid")
        assert pts.shape == (n, 2)
        assert ((pts >= 0) & (pts < 1)).all()

    def test_window_gives_exactly_n_points_inside_it(self, chir):
        w = (0.1, 0.25, 0.4, 0.9)
        pts = sample(777, seed=5, window=w, table=chir, placement="fixed-point")
        assert pts.shape == (777, 2)
        assert ((pts[:, 0] >= w[0]) & (pts[:, 0] < w[2]) & (pts[:, 1] >= w[1]) & (pts[:, 1] < w[3])).all()

    def test_same_seed_same_points_other_seed_other_points(self, chir):
        a = sample(500, seed=11, table=chir, placement="centroid")
        b = sample(500, seed=11, table=chir, placement="centroid")
        c = sample(500, seed=12, table=chir, placement="centroid")
        assert np.array_equal(a, b)
        assert not np.array_equal(a, c)

    def test_generator_seed_is_accepted(self, chir):
        a = sample(50, seed=np.random.default_rng(3), table=chir, placement="centroid")
        b = sample(50, seed=np.random.default_rng(3), table=chir, placement="centroid")
        assert np.array_equal(a, b)

    def test_no_duplicate_points_for_interior_placements(self, chir):
        for placement in ("centroid", "fixed-point"):
            pts = sample(4096, seed=1, table=chir, placement=placement)
            assert len(np.unique(pts.round(12), axis=0)) == 4096


class TestProgressive:
    def test_every_prefix_is_evenly_spread(self, chir):
        """Counts of any prefix in a 4 x 4 grid of cells stay close to the prefix's share."""
        runs = [sample(8192, seed=s, table=chir, placement="centroid") for s in range(8)]
        for m in (64, 300, 1000, 4096):
            worst = []
            for pts in runs:
                cells = np.floor(pts[:m] * 4).astype(int)
                counts = np.bincount(cells[:, 0] * 4 + cells[:, 1], minlength=16)
                worst.append(np.abs(counts - m / 16).max())
            # uniform random strays by about 2 sqrt(m/16) in the worst of 16 cells; require far less
            assert np.mean(worst) < max(2, 0.8 * np.sqrt(m / 16)), (m, worst)

    def test_n_between_levels_leaves_no_seam(self, chir):
        """The nearest-neighbour distance is as even for n between powers of 5 as at them."""
        from scipy.spatial import cKDTree

        spread = []
        for n in (3125, 5000, 7000, 15625):
            pts = sample(n, seed=4, table=chir, placement="centroid")
            d = cKDTree(pts).query(pts, k=2)[0][:, 1] * np.sqrt(n)
            spread.append(d.std() / d.mean())
        assert max(spread) < 1.3 * min(spread)


class TestUnbiased:
    """Each seed draws a rigid motion and a starting configuration: estimates average to the truth."""

    @staticmethod
    def _check(estimates, truth):
        est = np.asarray(estimates)
        se = est.std(ddof=1) / np.sqrt(len(est))
        assert abs(est.mean() - truth) < 4 * se + 1e-12, (est.mean(), truth, se)

    @pytest.mark.parametrize("placement", FIXED)
    def test_uniform_estimates_of_known_integrals_are_unbiased(self, chir, placement):
        disc = lambda p: ((p - [0.4, 0.55]) ** 2).sum(1) < 0.3**2  # noqa: E731
        cubic = lambda p: p[:, 0] ** 3 * p[:, 1]  # noqa: E731
        runs = [sample(256, seed=s, table=chir, placement=placement) for s in range(300)]
        self._check([disc(p).mean() for p in runs], np.pi * 0.09)
        self._check([cubic(p).mean() for p in runs], 0.125)

    def test_density_estimates_are_unbiased_importance_sampling(self, chir):
        img = np.add.outer(np.linspace(1, 3, 32), np.linspace(0, 1, 32)) ** 2
        g = lambda p: np.cos(3 * p[:, 0]) + p[:, 1]  # noqa: E731
        truth = np.sin(3) / 3 + 0.5
        est, counts = [], []
        for s in range(200):
            p = sample(300, density=img, seed=s, table=chir, placement="centroid")
            w = sampler.sample_intensity(p, 300, density=img)
            est.append(np.sum(g(p) / w))
            counts.append(len(p))
        self._check(est, truth)
        self._check(counts, 300)

    def test_density_count_is_n_in_expectation_with_a_callable(self, chir):
        f = lambda p: np.exp(-((p - 0.5) ** 2).sum(1) / 0.05)  # noqa: E731
        dens = sampler._density.as_density(f)  # the 256^2 grid of evaluations once, not per sample
        counts = [len(sample(400, density=dens, seed=s, table=chir, placement="centroid")) for s in range(100)]
        self._check(counts, 400)


class TestDensityShape:
    def test_dense_half_gets_its_share(self, chir):
        img = np.ones((8, 8))
        img[:, 4:] = 3.0  # right half three times denser
        pts = sample(20000, density=img, seed=1, table=chir, placement="centroid")
        right = (pts[:, 0] >= 0.5).mean()
        assert abs(right - 0.75) < 0.01

    def test_zero_density_region_gets_no_points(self, chir):
        img = np.ones((4, 4))
        img[:2, :] = 0.0  # top half empty (row 0 is the top)
        pts = sample(5000, density=img, seed=2, table=chir, placement="centroid")
        assert (pts[:, 1] < 0.5).all()

    def test_invert_swaps_dark_and_bright(self, chir):
        img = np.zeros((4, 4))
        img[:, :2] = 1.0
        pts = sample(3000, density=img + 0.0, invert=True, seed=3, table=chir, placement="centroid")
        assert (pts[:, 0] >= 0.5).all()


class TestBadInput:
    @pytest.mark.parametrize("n", [0, -5, 10**8 + 1, 2.5, "ten", True])
    def test_bad_n_is_a_one_line_value_error(self, chir, n):
        with pytest.raises(ValueError) as e:
            sample(n, table=chir, placement="centroid")
        assert "\n" not in str(e.value)

    @pytest.mark.parametrize("window", [(0, 0, 1.5, 1), (-0.1, 0, 1, 1), (0.5, 0.5, 0.5, 0.9), (0.6, 0, 0.2, 1), (1, 2)])
    def test_window_outside_the_square_is_a_value_error(self, chir, window):
        with pytest.raises(ValueError, match="window"):
            sample(10, window=window, table=chir, placement="centroid")

    def test_unknown_placement_is_a_value_error(self, chir):
        with pytest.raises(ValueError, match="unknown placement"):
            sample(10, table=chir, placement="random")

    def test_bad_density_leaves_no_partial_file(self, chir, tmp_path):
        out = tmp_path / "p.txt"
        with pytest.raises(ValueError):
            sample_command(10, density=np.full((4, 4), np.nan), output=out, table=chir, placement="centroid")
        assert not out.exists()
        assert list(tmp_path.iterdir()) == []


class TestCommandAndFiles:
    @pytest.mark.parametrize("ext", [".txt", ".csv", ".npy"])
    def test_sample_command_writes_points_by_extension(self, chir, tmp_path, ext):
        out = tmp_path / f"pts{ext}"
        summary = sample_command(100, seed=1, output=out, table=chir, placement="centroid")
        assert summary["points"] == 100 and summary["message"].startswith("Generated 100 samples in")
        pts = np.load(out) if ext == ".npy" else np.loadtxt(out, delimiter="," if ext == ".csv" else None)
        assert np.array_equal(pts, sample(100, seed=1, table=chir, placement="centroid"))

    def test_unknown_extension_is_refused_before_sampling(self, chir, tmp_path):
        with pytest.raises(ValueError, match="must end in"):
            sample_command(10, output=tmp_path / "p.bin", table=chir, placement="centroid")


class TestTable:
    def test_sampler_does_not_import_the_geometry_modules(self):
        """The sampler side reads the table only: no import of tiles, patches or reader."""
        import ast

        root = os.path.dirname(sampler.__file__)
        for name in ("sampler", "tiling", "descent", "uniform", "adaptive", "common", "placements", "density",
                     "spectrum", "integration", "plots"):
            path = os.path.join(root, f"{name}.py")
            if not os.path.exists(path):
                continue
            tree = ast.parse(open(path, encoding="utf-8").read())
            imported = set()
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom):
                    imported.add((node.module or "").split(".")[-1])
                    imported.update(a.name for a in node.names)
                elif isinstance(node, ast.Import):
                    imported.update(a.name.split(".")[-1] for a in node.names)
            assert not imported & {"tiles", "patches", "reader"}, (name, imported)

    def test_inconsistent_frequencies_are_refused(self):
        t = chirality_table()
        t["configurations"][0]["frequency"] = "2/3"
        t["configurations"][1]["frequency"] = "1/3"
        with pytest.raises(ValueError, match="Perron"):
            tiling_from_table(t)

    def test_wrong_child_chirality_is_refused(self):
        t = chirality_table()
        t["configurations"][0]["children"] = [0, 1, 0, 0, 1]
        with pytest.raises(ValueError, match="chirality"):
            tiling_from_table(t)

    def test_leaf_tiles_have_their_configuration_chirality(self, chir):
        lin, _, cfg = sampler.patch(chir, 2000, seed=1)
        assert (np.sign(np.linalg.det(lin)) == chir.chirality[cfg]).all()

    @pytest.mark.skipif(not HAS_REAL, reason="tables/pinwheel/configurations.json not generated yet")
    def test_real_table_samples_exactly_n_and_integrates_a_gaussian_well(self):
        truth = gaussian_integral()
        errs = []
        for s in range(8):
            p = sample(4096, seed=s, placement="centroid")
            assert p.shape == (4096, 2)
            errs.append(np.exp(-((p - 0.5) ** 2).sum(1) / (2 * 0.15**2)).mean() - truth)
        assert np.sqrt(np.mean(np.square(errs))) < 1e-4


class TestNesting:
    """What nests (README, "What nests"): with the fixed-point placement a tile's point is its
    digit-0 child's point, so in a sample's order the points of every coarser level of the same
    realisation come first: the first ~n/5 points are the level-1 tiles' points, the first ~n/25
    the level-2 tiles', and so on."""

    @pytest.mark.parametrize("n, seed", [(3125, 1), (20000, 2)])
    def test_fixed_point_samples_put_every_coarser_level_first(self, n, seed):
        pts, trace = uniform._trace_uniform(n, seed=seed, placement="fixed-point")
        path = trace["path"]
        keep_slot = 2  # c3, whose map fixes the fixed-point offset
        for j in (1, 2, 3):
            coarse = (path[:, -j:] == keep_slot).all(axis=1) & ~trace["reflected"]
            k = int(coarse.sum())
            assert abs(k - n / 5**j) < 4 * (n / 5**j) ** 0.5 + 4
            assert coarse[:k].all(), f"level-{j} points are not a prefix"

    def test_one_seed_gives_another_realisation_for_another_n(self):
        """Not a prefix across sizes: the tiling's scale follows n."""
        a, b = sample(1000, seed=3), sample(2000, seed=3)
        assert not np.allclose(a, b[:1000])


def test_a_table_edited_in_place_is_checked_again(tmp_path, monkeypatch):
    """The sampler skips re-reading a checked table only while its inode, size and times are
    unchanged and settled: a same-size edit in the same clock tick is still read and refused."""
    import shutil
    import time

    from pinsym.sampling import offsets
    from pinsym.tables.shipped import shipped_file

    table = tmp_path / "configurations.json"
    shutil.copy(shipped_file("pinwheel/configurations.json"), table)
    assert len(sample(10, seed=1, table=str(table))) == 10
    text = table.read_text()
    assert "pinsym.system/1" in text
    with open(table, "r+") as fh:  # same inode, same size
        fh.write(text.replace("pinsym.system/1", "pinsym.system/3", 1))
    with pytest.raises(ValueError):
        sample(10, seed=1, table=str(table))
    monkeypatch.setattr(offsets, "SETTLED_SECONDS", 0.0)  # timestamps trusted at once: a later tick
    shutil.copy(shipped_file("pinwheel/configurations.json"), table)
    assert len(sample(10, seed=1, table=str(table))) == 10
    time.sleep(0.05)  # past the clock tick of the copy, as a settled file would be
    stat = table.stat()
    with open(table, "r+") as fh:
        fh.write(text.replace("pinsym.system/1", "pinsym.system/3", 1))
    import os
    os.utime(table, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # mtime set back; ctime moves on
    with pytest.raises(ValueError):
        sample(10, seed=1, table=str(table))
