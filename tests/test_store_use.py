"""Observed use through the store: 'hanako was seen using cup-1' is logged and replayed."""

import subprocess
import sys

import pytest

from actowl.app.store import SEEN_USING, Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError


@pytest.fixture()
def store(tmp_path, example_scene):
    s = Store.create(
        tmp_path / "home.sqlite", example_scene, StoreConfig(settings=Settings(particles=30)), 0
    )
    yield s
    s.close()


def test_a_sighting_is_logged_and_replayed(store):
    event = store.record_use("cup-1", "hanako")
    assert event.kind == SEEN_USING
    scene = store.scene()
    assert scene.object("cup-1").seen == ("hanako",)
    learner = store.learner()
    assert learner.observations().sightings is not None
    assert learner.observations().sightings.sum() == 1


def test_bad_sightings_are_refused(store):
    with pytest.raises(SceneError, match="not in owners"):
        store.record_use("cup-1", "saburo")
    with pytest.raises(SceneError):
        store.record_use("nope", "hanako")


def test_edit_seen_command(tmp_path):
    db = tmp_path / "h.sqlite"
    run = [sys.executable, "-m", "actowl.cli"]
    scene = str(bundled_scene_path("example-small-house"))
    r = subprocess.run(
        [*run, "ask", scene, "--db", str(db), "--as", "hanako"],
        input="stop\n",
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    r = subprocess.run(
        [*run, "edit", "seen", "cup-1", "hanako", "--db", str(db), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert '"seen_using"' in r.stdout
    r = subprocess.run(
        [*run, "edit", "seen", "cup-1", "saburo", "--db", str(db)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and "not in owners" in r.stderr


def test_learner_settings_are_stored_and_used(tmp_path, example_scene):
    config = StoreConfig(
        settings=Settings(
            particles=30,
            reliability="learn",
            sharedness="soft",
            weights="auto",
            elimination=3.0,
            calibration="deviation",
        )
    )
    with Store.create(tmp_path / "s.sqlite", example_scene, config, 0) as s:
        pass
    with Store.open(tmp_path / "s.sqlite") as s:
        learner = s.learner()
        assert learner.config.reliability == "learn"
        assert learner.config.sharedness == "soft"
        assert learner.config.weights == "auto"
        assert learner.config.elimination == 3.0
        assert learner.config.calibration == "deviation"


def test_a_store_written_before_the_calibration_setting_opens_with_the_defaults():
    # the flat form of stores written before the settings were kept whole
    old = {
        "particles": 30,
        "selector": "exact-ig",
        "reliability": "fixed",
        "preclassify": True,
        "priors": {"Clock": 0.1},
        "backend": "rules",
        "forget_moved": True,
        "move_distance": 1.5,
        "max_age_days": None,
        "sharedness": "hard",
        "weights": None,
    }
    config = StoreConfig.from_json(old)
    assert config.settings == Settings(particles=30, selector="exact-ig", reliability="fixed")
    assert config.settings.elimination is None and config.settings.calibration == "none"


def test_the_settings_round_trip_whole_through_a_store(tmp_path, example_scene):
    settings = Settings(particles=20, selector="hybrid", weights={"position": 2.0, "color": 0.5},
                        reliability="fixed", reliability_value=0.8, skip_cooldown=5,
                        deviation_prior=(0.2, 4.0), calibration="deviation")  # fmt: skip
    with Store.create(tmp_path / "s.sqlite", example_scene, StoreConfig(settings=settings), 0):
        pass
    with Store.open(tmp_path / "s.sqlite") as s:
        assert s.config.settings == settings
        assert s.learner().config == settings


def test_ask_takes_the_learner_settings_for_a_new_store(tmp_path):
    db = tmp_path / "h.sqlite"
    scene = str(bundled_scene_path("example-small-house"))
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "actowl.cli",
            "ask",
            scene,
            "--db",
            str(db),
            "--as",
            "hanako",
            "--reliability",
            "fixed",
            "--sharedness",
            "soft",
            "--calibration",
            "deviation",
            "--selector",
            "hybrid",
        ],
        input="stop\n",
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    with Store.open(db) as s:
        assert s.learner().config.reliability == "fixed"
        assert s.learner().config.calibration == "deviation"
        assert s.learner().config.selector == "hybrid"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "actowl.cli",
            "ask",
            scene,
            "--db",
            str(tmp_path / "x.sqlite"),
            "--reliability",
            "sometimes",
        ],
        input="stop\n",
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and "--reliability" in r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "actowl.cli", "ask", scene, "--db", str(tmp_path / "y.sqlite"),
         "--selector", "best"],
        input="stop\n",
        capture_output=True,
        text=True,
        timeout=120,
    )  # fmt: skip
    assert r.returncode == 2 and "--selector" in r.stderr
    assert not (tmp_path / "y.sqlite").exists()
