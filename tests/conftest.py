import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene


@pytest.fixture(scope="session")
def example_scene():
    return load_scene(bundled_scene_path("example-small-house"))
