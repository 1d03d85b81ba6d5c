"""The API made of one router per concern answers as one application did: every method a
path takes is in a 405's Allow header, and the guard knows every route from the first
request on."""

from __future__ import annotations

import httpx
import pytest

from actowl.app.server import create_app, running
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene


@pytest.fixture
def client(tmp_path):
    db = tmp_path / "home.sqlite"
    scene = load_scene(bundled_scene_path("example-small-house"))
    Store.create(db, scene, StoreConfig(settings=Settings(particles=20)), seed=0).close()
    app = create_app(db)
    with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as c:
        yield c
    app.state.store.close()


@pytest.mark.parametrize(
    ("method", "path", "allow"),
    [
        ("PUT", "/api/objects/cup-1", "DELETE, PATCH"),
        ("POST", "/api/log", "GET"),
        ("GET", "/api/undo", "POST"),
        ("DELETE", "/api/scene", "GET"),
        ("PUT", "/api/objects/cup-1/owner", "POST"),
    ],
)
def test_a_405_names_every_method_of_the_path(client, method, path, allow):
    r = client.request(method, path)
    assert r.status_code == 405 and r.headers["allow"] == allow
    assert set(r.json()) == {"error"}


def test_the_first_write_is_guarded_as_every_later_one(client):
    # the guard's checks apply to a route's requests from the first one on
    r = client.post("/api/skip", content=b'{"object": "cup-1"}')
    assert r.status_code == 415
    r = client.post("/api/skip", json={"object": "cup-1"}, headers={"Origin": "http://evil.test"})
    assert r.status_code == 403
    assert client.post("/api/skip", json={"object": "cup-1"}).status_code == 200
