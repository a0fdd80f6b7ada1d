"""granshear from Python against gs-analyze: every analysis of the module on a run's frames
gives the numbers the command's JSON gives for the same frames (the same code underneath, so
to the last bit), and the module's own facts (the Lees-Edwards box, frames built from arrays,
the errors it raises). Needs GS_BUILD, the build directory with gs-sim and gs-analyze."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import granshear as gs

BUILD = os.environ.get("GS_BUILD", os.path.join(os.path.dirname(__file__), "..", "..", "build"))
SIM = os.path.join(BUILD, "gs-sim")
ANALYZE = os.path.join(BUILD, "gs-analyze")
START = 2.0  # the strain every frame analysis below starts from


def command(*args):
    out = subprocess.run([ANALYZE, *map(str, args), "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


@pytest.fixture(scope="session")
def run_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "run.h5"
    subprocess.run([SIM, "--grains", "400", "--inertial-number", "0.1", "--cohesion-number", "10",
                    "--strain", "6", "--frame-every", "0.1", "--seed", "5", "-q", "--output", str(path)],
                   check=True)
    return str(path)


def frames_from(path, strain):
    return list(gs.Run(path).frames(strain))


def same(python, report):
    """A number of the module equals the report's (a NaN is the JSON's null)."""
    if report is None:
        return math.isnan(python)
    return python == report


def same_estimate(python, report):
    assert same(python["mean"], report["mean"]) and same(python["error"], report["error"])
    assert python["plateau"] == report.get("plateau", python["plateau"])  # reports that carry it agree


def test_run_reads_what_info_reports(run_path):
    run = gs.Run(run_path)
    info = command("info", run_path)
    assert run.is_archive and run.frame_count == info["frames"]
    assert run.cohesion_number == 10.0 and run.inertial_number == 0.1 and run.shear_rate == 0.1
    frame = run.frame(run.frame_count - 1)
    assert len(frame) == 400 and frame.position.shape == (400, 2)
    assert np.all((frame.position >= 0) & (frame.position < [frame.box.length, frame.box.height]))
    observables = run.observables()
    assert len(observables["strain"]) == info["observable_samples"]
    assert np.all(np.diff(observables["strain"]) > 0)


def test_frame_observables_are_the_frames_sums(run_path):
    run = gs.Run(run_path)
    frames = frames_from(run_path, START)
    for frame in frames[::10]:
        o = gs.frame_observables(frame, run.shear_rate)
        assert o["solid_fraction"] == pytest.approx(np.sum(np.pi * frame.radius ** 2) / frame.box.area, rel=1e-12)
        assert o["coordination"] == pytest.approx(2 * len(frame.contacts["i"]) / len(frame), rel=1e-12)
        assert o["pressure"] == o["stress"][3]
    # Over the frames, sigma_yy averages to what gs-sim's samples of the same strains give.
    observables = run.observables()
    sampled = observables["pressure"][observables["strain"] >= START]
    recomputed = np.mean([gs.frame_observables(f, run.shear_rate)["pressure"] for f in frames])
    assert recomputed == pytest.approx(np.mean(sampled), rel=0.1)


def test_tessellation_matches_tessellate(run_path):
    report = command("tessellate", run_path, "--threads", "1")
    statistics = gs.TessellationStatistics()
    tessellation = gs.RadicalTessellation()
    for frame in gs.Run(run_path).frames():
        tessellation.compute(frame)
        assert tessellation.areas.sum() == pytest.approx(frame.box.area, rel=1e-10)
        statistics.add(tessellation)
    summary = statistics.summary()
    for key in ("frames", "hidden_grains", "max_area_error", "mean_local_solid_fraction",
                "min_local_solid_fraction", "max_local_solid_fraction", "margin"):
        assert summary[key] == report[key], key


@pytest.mark.parametrize("method", ["fft", "grains"])
def test_correlation_matches_correlate(run_path, method):
    report = command("correlate", run_path, "--method", method, "--from-strain", START, "--threads", "1")
    correlation = gs.Correlation(method=method)  # the command's default spacing for each method
    for frame in frames_from(run_path, START):
        correlation.accumulate(frame)
    summary = correlation.summary()
    assert summary["frames"] == report["frames"]
    assert list(summary["R"]) == report["R"] and list(summary["F"]) == report["F"]
    assert summary["correlation_length"]["holds"] == report["correlation_length"]["holds"]
    assert same(summary["correlation_length"]["scale"], report["correlation_length"]["scale"])
    assert summary["F"][0] == pytest.approx(1.0, abs=1e-12)  # the field's own variance


def test_persistence_matches_persistence(run_path):
    report = command("persistence", run_path, "--from-strain", START)["runs"][0]
    persistence = gs.ContactPersistence()
    for frame in frames_from(run_path, START):
        persistence.accumulate(frame)
    summary = persistence.compute().summary()
    assert summary["frames"] == report["frames"]
    assert list(summary["D"]) == report["D"] and list(summary["P"]) == report["P"]
    assert same(summary["persistence_strain"]["scale"], report["persistence_strain"]["scale"])
    assert summary["P"][0] == 1.0 and np.all(np.diff(summary["P"]) <= 1e-12)  # P(0) = 1, then decays
    assert not summary["too_coarse"]  # frames every 0.1, as P(D) needs


def test_motion_matches_motion(run_path):
    options = ("--max-lag", 2, "--fit-from", 0.5, "--fit-to", 2)
    report = command("motion", run_path, "--from-strain", START, *options)
    motion = gs.Motion(max_lag=2, fit_from=0.5, fit_to=2)
    for frame in frames_from(run_path, START):
        motion.accumulate(frame)
    summary = motion.compute().summary()
    assert summary["frames"] == report["frames"]
    assert list(summary["msd_y"]) == report["msd_y"] and list(summary["msd_x"]) == report["msd_x"]
    for key in ("D_yy", "error", "fit_from", "fit_to", "origins"):
        assert same(summary["diffusion"][key], report["diffusion"][key])
    assert same(summary["d2min"]["median"], report["d2min"]["median"])
    assert list(summary["d2min"]["histogram"]) == report["d2min"]["histogram"]
    # The unwrapped centres are the frame's image counts applied to its lattice.
    frame = gs.Run(run_path).frame(10)
    L, delta, H = frame.box.length, frame.box.offset, frame.box.height
    expected = frame.position + frame.image[:, :1] * [L, 0.0] + frame.image[:, 1:] * [delta, H]
    assert np.array_equal(frame.unwrapped, expected)
    assert summary["diffusion"]["D_yy"] > 0 and len(motion.d2min(0)) == len(frame)


def test_fields_match_fields(run_path, tmp_path):
    import h5py
    out = tmp_path / "fields.h5"
    report = command("fields", run_path, "--from-strain", START, "-o", out)
    fields = gs.Fields(gs.Run(run_path).shear_rate)
    for frame in frames_from(run_path, START):
        fields.accumulate(frame)
    maps = fields.finish().maps()
    with h5py.File(out) as f:
        assert np.array_equal(maps["solid_fraction"], f["fields/solid_fraction"][:])
        assert np.array_equal(maps["contact_stress_xy"], f["fields/contact_stress"][:, :, 0, 1])
    assert maps["nx"] == report["nx"] and same(maps["integral_error"], report["integral_error"])
    assert maps["integral_error"] < 1e-12  # the maps integrate to the cell's totals


def test_rheology_profile_and_laws_match_the_commands(run_path):
    report = command("rheology", run_path)
    run = gs.Run(run_path)
    rheology = gs.Rheology(run.observables(), run.inertial_number, run.cohesion_number)
    summary = rheology.summary()
    assert summary["steady_from_strain"] == report["steady_from_strain"]
    for key in ("solid_fraction", "sigma_yy", "shear_stress", "effective_friction", "coordination"):
        same_estimate(summary[key], report[key])
    observables = run.observables()
    steady = observables["strain"] >= summary["steady_from_strain"]
    same_estimate(gs.block_average(observables["solid_fraction"][steady]), report["solid_fraction"])
    mu = summary["effective_friction"]["mean"]
    assert mu == summary["shear_stress"]["mean"] / summary["sigma_yy"]["mean"]  # a ratio of means
    profile = gs.FlowProfile(run.shear_rate)
    for frame in frames_from(run_path, rheology.steady_strain):
        profile.accumulate(frame)
    rheology.take_flow(profile.finish())
    assert rheology.summary()["flow_state"] == report["flow_state"]
    assert rheology.summary()["steady"] == report["steady"]
    laws = command("laws", run_path)
    fits = gs.fit_laws([rheology])
    assert len(fits) == len(laws) == 1
    assert fits[0]["fitted_runs"] == laws[0]["fitted_runs"]
    assert fits[0]["friction_verdict"] == laws[0]["friction_verdict"]


def test_profile_matches_profile(run_path):
    report = command("profile", run_path, "--from-strain", START)
    profile = gs.FlowProfile(0.1)
    for frame in frames_from(run_path, START):
        profile.accumulate(frame)
    profile.finish()
    assert list(profile.v_x) == report["v_x"] and list(profile.solid_fraction) == report["solid_fraction"]
    assert list(profile.sigma_xy) == report["sigma_xy"] and profile.state == report["state"]
    assert profile.summary()["localisation"] == report["localisation"]
    assert np.mean(profile.local_shear_rate) == pytest.approx(1.0, abs=1e-12)  # the mean of g is the imposed rate


@pytest.mark.parametrize("bond", ["contact", "lasting"])
def test_clusters_and_voids_match_clusters(run_path, bond):
    report = command("clusters", run_path, "--bond", bond, "--from-strain", START, "--threads", "1")
    clusters = gs.ContactClusters(bond=bond)
    voids = gs.VoidRegions()
    tessellation = gs.RadicalTessellation()
    for frame in gs.Run(run_path).frames():
        if frame.strain < START:
            clusters.prime(frame)
        elif clusters.accumulate(frame):
            voids.accumulate(frame, tessellation.compute(frame))
    summary = clusters.finish().summary()
    assert summary["frames"] == report["frames"]
    for key in ("mass_weighted_size", "largest_fraction", "clusters_per_frame", "percolating_mass_fraction"):
        same_estimate(summary[key], report[key])
    assert same(summary["lifetime"]["mean"], report["lifetime"]["mean"])
    assert list(summary["size"]) == report["size_distribution"]["size"]
    # Every grain is in one cluster: the sizes times their counts are the grains of a frame.
    assert np.dot(summary["size"], summary["clusters_per_frame_of_size"]) == pytest.approx(400)
    same_estimate(voids.summary()["void_fraction"], report["voids"]["void_fraction"])


def test_network_matches_network(run_path):
    report = command("network", run_path, "--from-strain", START, "--rdf-every", "1", "--threads", "1")
    run = gs.Run(run_path)
    network = gs.NetworkAnalysis(run.shear_rate, friction=run.number("friction"),
                                 stiffness=run.number("stiffness"))
    for frame in run.frames(START):
        network.accumulate(frame)
    summary = network.summary()
    assert summary["frames"] == report["frames"]
    same_estimate(summary["mu"], report["mu"])
    for name in ("a_c", "a_n", "a_t", "a_l"):
        same_estimate(summary["anisotropy"][name], report["anisotropy"][name])
    same_estimate(summary["stress_parts"]["tensile"]["share_of_p"], report["stress_parts"]["tensile"]["share_of_p"])
    assert list(summary["g"]) == report["pair_correlation"]["g"]
    # The parts of the contact stress add up to it: normal + tangential = contact.
    parts = summary["stress_parts"]
    assert parts["normal"]["share_of_p"]["mean"] + parts["tangential"]["share_of_p"]["mean"] == \
        pytest.approx(parts["contact"]["share_of_p"]["mean"], rel=1e-12)


def test_box_holds_the_lees_edwards_conventions():
    box = gs.Box(10.0, 8.0, 3.0)
    # Leaving through the top re-enters at the bottom, shifted by -delta in x.
    wrapped, crossings = box.wrap(np.array([[5.0, 8.5]]))
    assert np.allclose(wrapped, [[2.0, 0.5]]) and list(crossings[0]) == [0, 1]
    # The image above of a point is shifted by +delta; its minimum-image separation is 0.
    above = box.image(np.array([[1.0, 1.0]]), 0, 1)
    assert np.allclose(above, [[4.0, 9.0]])
    assert np.allclose(box.minimum_image(above - [[1.0, 1.0]]), [[0.0, 0.0]])
    s = box.to_fractional(np.array([[4.0, 4.0]]))
    assert np.allclose(box.from_fractional(s), [[4.0, 4.0]])


def test_a_frame_of_ones_own_arrays_tessellates_to_the_cell():
    rng = np.random.default_rng(3)
    box = gs.Box(12.0, 12.0, 2.5)
    n = 100
    frame = gs.Frame(box, rng.uniform(0, 12.0, size=(n, 2)), rng.uniform(0.4, 0.6, size=n))
    assert frame.mass.mean() == pytest.approx(1.0)  # one density, mean mass 1 (docs/notation.md)
    tessellation = gs.RadicalTessellation().compute(frame)
    assert tessellation.areas.sum() == pytest.approx(box.area, rel=1e-10)


def test_damping_ratio_gives_back_its_restitution():
    # A linear spring-dashpot collision restitutes e = exp(-zeta pi / sqrt(1 - zeta^2)).
    for e in (0.1, 0.5, 0.9):
        zeta = gs.damping_ratio(e)
        assert math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)) == pytest.approx(e, rel=1e-12)


def test_bad_arguments_raise_with_the_value():
    box = gs.Box(5.0, 5.0)
    with pytest.raises(ValueError, match="shape"):
        gs.Frame(box, np.zeros((3, 3)), np.ones(3))
    with pytest.raises(ValueError, match="radius"):
        gs.Frame(box, np.ones((3, 2)), np.ones(2))
    with pytest.raises(ValueError, match="'x'"):
        gs.Correlation(method="x")
    with pytest.raises(ValueError, match="bond"):
        gs.ContactClusters(bond="glue")
    with pytest.raises(ValueError):
        gs.Box(-1.0, 1.0)
    with pytest.raises(gs.InputError, match="no-such-run.h5"):
        gs.Run("no-such-run.h5")
    with pytest.raises(gs.InputError):
        gs.Frame(box, np.array([[1.0, 1.0]]), np.array([-0.5]))  # a negative radius


def test_the_worked_example_runs_as_docs_python_md_writes_it(run_path, tmp_path):
    example = os.path.join(os.path.dirname(__file__), "..", "examples", "local_solid_fraction.py")
    picture = tmp_path / "nu.png"
    out = subprocess.run(["/usr/bin/python3", example, run_path, str(picture)], check=True, capture_output=True,
                         text=True, env={**os.environ})
    assert "mean nu_i" in out.stdout and picture.stat().st_size > 10000
