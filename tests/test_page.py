"""The map page in headless Chromium (Debian's /usr/bin/chromium, driven by Playwright)."""

from __future__ import annotations

from pathlib import Path

import httpx
import pytest

from actowl.app.server import create_app, running
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip
OUT = Path(__file__).resolve().parent.parent / "test-output"
TOKEN = "page-token"

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="Debian's chromium is not installed"),
]


@pytest.fixture
def page_url(tmp_path):
    scene = load_scene(bundled_scene_path("example-small-house"))
    db = tmp_path / "home.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=40), priors={"Clock": 0.1, "Potted Plant": 0.1}),
                 seed=0).close()  # fmt: skip
    app = create_app(db, token=TOKEN)
    with running(app) as url:
        yield f"{url}/?token={TOKEN}"
    app.state.store.close()


def test_answer_through_the_form_changes_the_marker(page_url):
    from playwright.sync_api import sync_playwright

    OUT.mkdir(exist_ok=True)
    external: list[str] = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1300, "height": 850})
            page.set_default_timeout(10_000)
            page.on("request", lambda r: None if r.url.startswith(page_url.split("/?")[0])
                    else external.append(r.url))  # fmt: skip
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(page_url)
            page.wait_for_selector("#status:text('ready')")
            assert page.locator("circle.marker").count() == 12
            assert page.locator("rect.area").count() == 4
            target = page.get_attribute("#question-text", "data-object")
            assert target
            marker = page.locator(f"#marker-{target}")
            before_owner = marker.get_attribute("data-owner")
            before_fill = marker.get_attribute("fill")
            colors = page.evaluate("state.colors")
            # answer as someone whose colour differs from the marker's now
            responder = next(o for o in ("taro", "hanako", "jiro") if colors[o] != before_fill)
            page.screenshot(path=str(OUT / "page-before.png"))
            page.select_option("#responder", responder)
            page.fill("#answer-text", "it's mine")
            page.click("#answer-button")
            page.wait_for_function(
                "([id, who]) => document.getElementById('marker-' + id)"
                ".getAttribute('data-owner') === who",
                arg=[target, responder],
            )
            assert marker.get_attribute("fill") == colors[responder] != before_fill
            assert before_owner != responder or before_fill != colors[responder]
            assert float(marker.get_attribute("data-confidence") or 0) > 0.9
            page.wait_for_selector("#log li")
            assert f"({responder}) → {responder} [tell]" in page.inner_text("#log")
            assert page.get_attribute("#question-text", "data-object") != target
            # an instruction highlights the resolved object
            page.select_option("#speaker", responder)
            page.fill("#instruction-text", f"bring me {responder}'s {_class_word(target)}")
            page.click("#resolve-button")
            page.wait_for_selector("#highlight")
            assert page.get_attribute("#resolution", "data-object") == target
            page.screenshot(path=str(OUT / "page-after.png"))
            assert not errors, errors
        finally:
            browser.close()
    assert not external, external


def _class_word(object_id: str) -> str:
    scene = load_scene(bundled_scene_path("example-small-house"))
    return scene.object(object_id).class_.lower()


@pytest.fixture
def open_page_url(tmp_path):
    """A server without a token: the page's writes go through the checks against other sites
    (JSON content type, same Origin) and must pass them."""
    scene = load_scene(bundled_scene_path("example-small-house"))
    db = tmp_path / "home.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=40), priors={"Clock": 0.1, "Potted Plant": 0.1}),
                 seed=0).close()  # fmt: skip
    app = create_app(db)
    with running(app) as url:
        yield f"{url}/"
    app.state.store.close()


def test_answer_skip_and_undo_through_the_page_without_a_token(open_page_url):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1300, "height": 850})
            page.set_default_timeout(10_000)
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(open_page_url)
            page.wait_for_selector("#status:text('ready')")
            first = page.get_attribute("#question-text", "data-object")
            page.select_option("#responder", "hanako")
            page.fill("#answer-text", "it's mine")
            page.click("#answer-button")
            page.wait_for_selector("#status:text('answer saved')")
            second = page.get_attribute("#question-text", "data-object")
            assert second and second != first
            page.click("#skip-button")
            page.wait_for_selector(f"#status:text('skipped {second}')")
            page.click("#undo-button")  # a POST that names nothing: {} as JSON
            page.wait_for_selector(f"#status:text('undid the answer about {second}')")
            page.click("#undo-button")
            page.wait_for_selector(f"#status:text('undid the answer about {first}')")
            log = page.inner_text("#log")
            assert "(hanako) → hanako [tell]" in log and "skipped" in log
            assert log.count("undo #") == 2
            assert not errors, errors
        finally:
            browser.close()
    with httpx.Client(base_url=open_page_url, timeout=10) as client:
        kinds = [e["kind"] for e in client.get("api/log").json()["events"]]
    assert kinds == ["answer", "skip", "undo", "undo"]


def test_a_doubtful_answer_is_confirmed_on_the_page(open_page_url):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1300, "height": 850})
            page.set_default_timeout(10_000)
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(open_page_url)
            page.wait_for_selector("#status:text('ready')")
            first = page.get_attribute("#question-text", "data-object")
            page.select_option("#responder", "hanako")
            page.fill("#answer-text", "Jiro का है")  # the one-name fallback: 0.6
            page.click("#answer-button")
            page.wait_for_selector("#status:text('please confirm above')")
            assert "So it's Jiro's? (yes or no)" in page.inner_text("#understood")
            assert page.get_attribute("#question-text", "data-object") == first  # not stored
            page.fill("#answer-text", "yes")
            page.click("#answer-button")
            page.wait_for_selector("#status:text('answer saved')")
            assert "understood: jiro" in page.inner_text("#understood")
            assert page.get_attribute("#question-text", "data-object") != first
            assert not errors, errors
        finally:
            browser.close()
    with httpx.Client(base_url=open_page_url, timeout=10) as client:
        told = [
            (e["kind"], e.get("data", {}).get("effect"))
            for e in client.get("api/log").json()["events"]
        ]
    assert [k for k, _ in told] == ["answer", "answer"]
