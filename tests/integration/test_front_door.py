"""The Python front door is the YAML path: the same figures as the CLI, the same error report,
the same run folder; stepping in seconds; setup-time resources from the engine's vehicle.

References: the CLI's own ``summary.json`` for the same scenario and overrides (figures must be
equal exactly: both runs are the same deterministic computation); the vehicle file's mass block
for the mass JSBSim flies with; JSBSim's published ``atmo/rho`` for the density the engine uses.
"""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import vortexhub
from vortexhub.cli import app
from vortexhub.core.config.vehicle import VehicleConfig

SHORT_WING = ["run.steps=6"]


def test_python_run_gives_the_cli_figures_exactly(tmp_path):
    cli = CliRunner().invoke(app, ["run", "swept_wing", "--quiet", "--out",
                                   str(tmp_path / "cli"), *sum([["--set", s] for s in SHORT_WING],
                                                               [])])
    assert cli.exit_code == 0, cli.output
    from_cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    result = vortexhub.run("swept_wing", SHORT_WING, out=tmp_path / "py")
    assert result.summary["status"] == "OK" and result.run_dir == tmp_path / "py"
    assert result.figures == from_cli["figures"]
    assert (tmp_path / "py" / "run.mcap").is_file()
    assert json.loads((tmp_path / "py" / "summary.json").read_text())["figures"] == \
        from_cli["figures"]


def test_simulation_steps_in_seconds_and_finishes_like_run(tmp_path):
    whole = vortexhub.run("vortex_ring", ["run.steps=12"], out=tmp_path / "whole")
    sim = vortexhub.Simulation("vortex_ring", ["run.steps=12"], out=tmp_path / "steps")
    assert sim.t is None and sim.tick == 0 and sim.dt == pytest.approx(0.02)
    assert sim.step() == 0.0                        # outputs of t_0 computed
    assert sim.run_until(0.1) == pytest.approx(0.1)  # every tick up to t = 0.1 s
    assert sim.tick == 6 and not sim.done
    n = sim["aero/n_particles"]
    assert n.shape == () and float(n) > 0
    assert sim.signals["aero/particles"].shape == (-1, 7)
    with pytest.raises(KeyError, match="no signal 'aero/nope'"):
        sim["aero/nope"]
    sim.run_until(10.0)                               # past the end: stops at the last tick
    assert sim.done and sim.t == pytest.approx(sim.t_end)
    result = sim.finish()
    assert result.figures == whole.figures
    assert (tmp_path / "steps" / "summary.json").is_file()
    with pytest.raises(RuntimeError, match="has finished"):
        sim.step()


def test_a_config_typo_from_python_gets_the_did_you_mean_report():
    with pytest.raises(vortexhub.ConfigError) as err:
        vortexhub.load_scenario("swept_wing", ["engine.wake.p_per_stp=2"])
    assert "did you mean 'p_per_step'" in str(err.value)
    with pytest.raises(vortexhub.ConfigError) as err:
        vortexhub.Simulation({"run": {"dt": 0.01, "stpes": 10}, "engine": {"rhoo": 1.0}})
    text = str(err.value)
    assert "<mapping>: run.stpes: unknown key (did you mean 'steps'?)" in text
    assert "engine.rhoo" in text and "did you mean 'rho'" in text


def test_a_mapping_scenario_resolves_files_against_base_dir(tmp_path):
    from vortexhub.core.config import find_scenario

    folder = find_scenario("swept_wing").parent
    scenario = vortexhub.load_scenario(
        {"case": "from_python", "run": {"dt": 0.0025, "steps": 3},
         "engine": {"rho": 0.93, "state": {"v_N": [49.7, 0, 0], "euler_deg": [0, 4.2, 0]},
                    "vehicle": {"include": "vehicles/weber_wing.yaml"}},
         "plugins": {"log": {"enabled": False}}},
        base_dir=folder)
    assert scenario.case == "from_python" and list(scenario.plugins) == ["aero"]
    result = vortexhub.Simulation(scenario, out=tmp_path).run()
    assert result.summary["status"] == "OK" and np.isfinite(result.figures["final_CL"])


def test_glider_flies_with_the_engine_vehicles_mass_and_jsbsims_density(tmp_path):
    """glider_freeflight names its vehicle once: JSBSim's mass is the resource the engine's
    vehicle provides (``check`` resolves it), and the engine's density is JSBSim's atmo/rho."""
    sim = vortexhub.Simulation("glider_freeflight", ["run.t_end=0.04"], out=tmp_path)
    assert sim.scenario.plugins["fdm"].config.mass is None  # nothing but the engine's block
    sim.step(3)
    vehicle = VehicleConfig.model_validate(sim.scenario.engine.vehicle)
    fdm, aero = sim.bus.plugins["fdm"], sim.bus.plugins["aero"]
    assert fdm.mass_props == vehicle.mass
    rho = float(sim["atmo/rho"])
    assert rho == pytest.approx(1.1117, abs=2e-4)  # ISA at 1000 m
    assert aero._rho() == rho
    assert sim.finish().summary["status"] == "OK"
    with pytest.raises(vortexhub.ConfigError, match="plugins.fdm: plugin 'fdm' requires "
                                                    "resource 'vehicle/mass'"):
        vortexhub.check("glider_freeflight", ["engine.vehicle.mass=null"])


def test_checkpoint_every_and_restart_give_the_uninterrupted_figures(tmp_path):
    """The glider (engine + JSBSim) saved at tick 4 and restarted from the file."""
    overrides = ["run.t_end=0.064"]
    whole = vortexhub.run("glider_freeflight", overrides, out=tmp_path / "whole")
    first = vortexhub.Simulation("glider_freeflight", overrides, out=tmp_path / "first",
                                 checkpoint_every=4)
    first.step(4)
    saved = first.run_dir / "checkpoint.pkl"
    assert saved.is_file()
    first.finish()
    again = vortexhub.Simulation("glider_freeflight", overrides, out=tmp_path / "again",
                                 restart=saved)
    assert again.run().figures == whole.figures


def test_cli_checkpoint_and_restart(tmp_path):
    """`vortexhub run --checkpoint-every` then `--restart FILE`: the uninterrupted figures; a
    missing or foreign checkpoint is refused with exit 2 before a run folder is made."""
    base = ["run", "vortex_ring", "--quiet", "--set", "run.steps=10"]
    runner = CliRunner()
    plain = runner.invoke(app, [*base, "--out", str(tmp_path / "plain")])
    saved = runner.invoke(app, [*base, "--checkpoint-every", "4", "--out", str(tmp_path / "a")])
    assert plain.exit_code == 0 and saved.exit_code == 0, saved.output
    again = runner.invoke(app, [*base, "--restart", str(tmp_path / "a" / "checkpoint.pkl"),
                                "--out", str(tmp_path / "b")])
    assert again.exit_code == 0, again.output
    figures = [json.loads((tmp_path / d / "summary.json").read_text())["figures"]
               for d in ("plain", "b")]
    assert figures[0] == figures[1]
    missing = runner.invoke(app, [*base, "--restart", str(tmp_path / "nope.pkl"),
                                  "--out", str(tmp_path / "c")])
    assert missing.exit_code == 2 and "cannot read the file" in missing.output
    foreign = runner.invoke(app, [*base, "--set", "run.dt=0.01", "--restart",
                                  str(tmp_path / "a" / "checkpoint.pkl"),
                                  "--out", str(tmp_path / "d")])
    assert foreign.exit_code == 2 and "differs at run.dt" in foreign.output
    assert not (tmp_path / "c").exists() and not (tmp_path / "d").exists()


def test_lattice_matrix_frame_comes_from_the_engine_config(tmp_path):
    sim = vortexhub.Simulation("swept_wing", ["engine.lattice.matrix_frame=B",
                                              "plugins.log.enabled=false",
                                              "plugins.vtk.enabled=false"], out=tmp_path)
    sim.start()
    assert sim.bus.plugins["aero"].coupling.matrix_frame == "B"
    sim.finish()


def test_check_finds_an_fmu_step_that_does_not_fit_the_run():
    """The loader gives plugin configs the run's dt and their period: the FMU's ``step`` is
    checked before the run (it was found only at setup)."""
    with pytest.raises(vortexhub.ConfigError, match=r"plugins\.ctrl\.config: step: config step "
                                                    r"= 0\.02 s but the plugin runs every 1 "):
        vortexhub.check("glider_pitch_hold", ["plugins.ctrl.config.step=0.02"])
    vortexhub.check("glider_pitch_hold", ["plugins.ctrl.config.step=0.016",
                                          "plugins.ctrl.period=2"])
