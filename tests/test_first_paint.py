"""The map page's first paint and its labels, in Debian's headless Chromium (Playwright).

The first paint is taken with JavaScript turned off: what a plain screenshot shows before any
script has run must already be the map and the real question.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from actowl.app.server import create_app, running
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip
OUT = Path(__file__).resolve().parent.parent / "test-output"

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="Debian's chromium is not installed"),
]


def serve(tmp_path, scene):
    db = tmp_path / "home.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=30)), seed=0).close()
    return create_app(db)


@pytest.fixture(params=["example", "generated"])
def scene(request):
    if request.param == "example":
        return load_scene(bundled_scene_path("example-small-house"))
    return load_scene(generate_scene("household", owners=5, objects=60, seed=1))


def test_first_paint_shows_the_map_and_the_real_question(tmp_path, scene):
    from PIL import Image
    from playwright.sync_api import sync_playwright

    OUT.mkdir(exist_ok=True)
    app = serve(tmp_path, scene)
    with running(app) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            import httpx

            question = httpx.get(f"{url}/api/question").json()
            context = browser.new_context(java_script_enabled=False,
                                          viewport={"width": 1300, "height": 850})  # fmt: skip
            page = context.new_page()
            page.goto(url + "/")
            shot = OUT / f"first-paint-{scene.name}.png"
            page.screenshot(path=str(shot))
            assert page.inner_text("#question-text") == question["text"]
            assert page.get_attribute("#question-text", "data-object") == question["object"]
            assert page.locator("circle.marker").count() == len(scene.objects)
            assert page.locator("rect.area").count() == len(scene.areas)
            assert page.locator("circle.ring.question").count() == 1
            assert page.locator("#responder option").count() == len(scene.owners)
            # the screenshot itself: the map's panel is drawn (area fill and markers), not blank
            box = page.locator("#map").bounding_box()
            assert box is not None and box["width"] > 300 and box["height"] > 150
            image = Image.open(shot).convert("RGB")
            region = image.crop((int(box["x"]), int(box["y"]),
                                 int(box["x"] + box["width"]), int(box["y"] + box["height"])))  # fmt: skip
            pixels = [
                region.getpixel((x, y))
                for x in range(0, region.width, 2)
                for y in range(0, region.height, 2)
            ]
            area_fill = sum(1 for px in pixels if px == (0xF4, 0xF1, 0xEA))
            dark = sum(1 for r, g, b in pixels if r + g + b < 200)  # marker rims and labels
            assert area_fill > 0.3 * len(pixels) and dark > 100
        finally:
            browser.close()
    app.state.store.close()


def test_labels_do_not_overlap_and_stay_on_the_map(tmp_path, scene):
    from playwright.sync_api import sync_playwright

    app = serve(tmp_path, scene)
    with running(app) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1300, "height": 850})
            page.set_default_timeout(10_000)
            page.goto(url + "/")
            page.wait_for_selector("#status:text('ready')")
            boxes = page.evaluate(
                """() => [...document.querySelectorAll(
                     '#map text.marker-label, #map text.furniture-label')].map((t) => {
                     const r = t.getBoundingClientRect();
                     return [t.textContent, r.left, r.top, r.right, r.bottom]; })"""
            )
            frame = page.evaluate(
                "() => { const r = document.getElementById('map').getBoundingClientRect();"
                " return [r.left, r.top, r.right, r.bottom]; }"
            )
        finally:
            browser.close()
    app.state.store.close()
    assert len(boxes) == len(scene.objects) + len(scene.furniture)
    clashes = [
        (a[0], b[0])
        for i, a in enumerate(boxes)
        for b in boxes[i + 1 :]
        if min(a[3], b[3]) - max(a[1], b[1]) > 0.5 and min(a[4], b[4]) - max(a[2], b[2]) > 0.5
    ]
    assert clashes == []
    outside = [
        b[0]
        for b in boxes
        if b[1] < frame[0] - 0.5
        or b[3] > frame[2] + 0.5
        or b[2] < frame[1] - 0.5
        or b[4] > frame[3] + 0.5
    ]
    assert outside == []
