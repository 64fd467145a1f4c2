"""The live browser viewer, driven as a person would: a real (headless) Chromium opens the page,
the scene must render, and a click on the page's turn button must turn the robot; for humanoid16's
and the G1's shipped policies."""

from __future__ import annotations

import math
import shutil
import socket
import threading
import time

import numpy as np
import pytest

CHROMIUM, CHROMEDRIVER = shutil.which("chromium"), shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(
    not (CHROMIUM and CHROMEDRIVER), reason="needs Debian's chromium and chromium-driver (.ci/run installs them)"
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture()
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--use-gl=angle",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--window-size=480,320",  # the size of the render the test reads back: less to draw in software
    ):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


@pytest.fixture(params=["humanoid16", "g1"])
def viewer(request):
    """The viewer of each robot's shipped policy, as ``python -m humanoid_rl.view [robot=g1]`` starts it."""
    from humanoid_rl.cli import SHIPPED_POLICIES
    from humanoid_rl.view import LiveWalk, Viewer

    walk = LiveWalk(SHIPPED_POLICIES[request.param])
    v = Viewer(walk, port=_free_port())
    thread = threading.Thread(target=v.run, daemon=True)
    thread.start()
    yield v
    v.close()
    thread.join(timeout=10)


def _rendered_scene(viewer, seconds: float = 180.0) -> np.ndarray:
    """The 3D view as the page draws it, asked of the page through the viewer's own server (viser's
    ``get_render``: the page renders one frame and sends it back). ChromeDriver's screenshot gives
    up after 10 s of a busy renderer, as a software-rendering browser's is on a loaded machine; this
    waits up to ``seconds``."""
    clients = list(viewer.server.get_clients().values())
    assert clients, "the page never connected to the viewer"
    return np.asarray(clients[0].get_render(height=320, width=480, timeout=seconds)).astype(int)


def _wait(condition, seconds: float):
    """``condition()``'s first truthy value within ``seconds``, else False."""
    from selenium.common.exceptions import TimeoutException

    end = time.monotonic() + seconds
    while True:
        try:
            if value := condition():
                return value
        except TimeoutException:  # on a loaded machine the page's renderer can be busy past ChromeDriver's 10 s
            if time.monotonic() >= end:
                raise  # busy for the whole wait: that is a failure
        if time.monotonic() >= end:
            return False
        time.sleep(0.2)


@pytest.mark.duration(25)
def test_the_page_renders_the_robot_and_its_turn_button_turns_it(viewer, browser):
    from selenium.webdriver.common.by import By

    browser.get(viewer.url)
    turn_left = None

    def button_ready():
        nonlocal turn_left
        found = [b for b in browser.find_elements(By.TAG_NAME, "button") if b.text.strip() == "Turn left 45°"]
        turn_left = found[0] if found else None
        return turn_left is not None

    assert _wait(button_ready, 60), "the page never showed its controls"
    # not blank: the 3D view shows the orange robot and the grey ground (the scene arrives after the
    # controls: rendered again until it is there, for up to 20 s)
    scene = robot = None

    def robot_drawn() -> bool:
        nonlocal scene, robot
        scene = _rendered_scene(viewer)
        r, g, b = scene[..., 0], scene[..., 1], scene[..., 2]
        robot = (r > 120) & (r - b > 70) & (r > g) & (g > b)  # the robot's orange, lit or shaded; the ground is bluish
        return robot.sum() > 200

    assert _wait(robot_drawn, 20), f"no robot in the rendered view ({robot.sum()} orange pixels of 480 x 320)"
    assert scene.std() > 10
    walk = viewer.walk

    def off_course(direction: float) -> float:  # the robot's heading from a direction, wrapped to +-pi
        return abs((walk.heading - direction + math.pi) % (2 * math.pi) - math.pi)

    # it walks along its command (the heading sways with the gait: wait for a moment inside 20 degrees)
    assert _wait(lambda: off_course(walk.direction) < math.radians(20), 20), math.degrees(off_course(walk.direction))
    assert walk.falls == 0
    before = walk.direction
    turn_left.click()
    assert _wait(lambda: abs(walk.direction - (before + math.radians(45))) < 1e-6, 10), "the click set no new command"
    target = walk.direction
    # the robot turns towards the new command (it takes about a second on a fast machine)
    assert _wait(lambda: off_course(target) < math.radians(15), 60), (math.degrees(walk.heading), math.degrees(target))
    assert walk.falls == 0
    # the keyboard: W speeds the command up by 0.1 m/s
    from selenium.webdriver.common.action_chains import ActionChains

    speed = walk.speed
    browser.find_element(By.TAG_NAME, "body").click()
    ActionChains(browser).send_keys("w").perform()
    assert _wait(lambda: abs(walk.speed - (speed + 0.1)) < 1e-6, 10), (speed, walk.speed)
    # X stops a policy trained to stand; one that was not slows to its slowest trained speed
    stop = 0.0 if walk.can_stand else walk.speed_range[0]
    for _ in range(3):  # X is idempotent: pressed again if a loaded machine's browser dropped the key event
        ActionChains(browser).send_keys("x").perform()
        if _wait(lambda: abs(walk.speed - stop) < 1e-6, 10):
            break
    assert abs(walk.speed - stop) < 1e-6, (stop, walk.speed)
