"""`aim65 thesis` on the panel: the replies BASIC takes make the pose, and after the move
the terminal pane shows the leg table."""
import asyncio

from aim65.config import MachineConfig
from aim65.frontend.live import LiveMachine
from aim65.frontend.panel.app import PanelApp
from aim65.frontend.panel.model import Runner
from aim65.frontend.views import views_for
from basic.session import machine_with_basic
from cli.frontend import VIEWS
from cli.thesis_panel import PoseWatcher, replies_pose
from peripherals.robot import RobotOptions
from thesis.session import PROMPT, ThesisRun


def test_the_pose_is_the_first_six_numbers_of_the_replies():
    assert replies_pose(["? 1,2", " 20,0,0,0"]) == (1.0, 2.0, 20.0, 0.0, 0.0, 0.0)
    assert replies_pose(["? 0,0,20,0,0,0,7"]) == (0.0, 0.0, 20.0, 0.0, 0.0, 0.0)   # ?EXTRA IGNORED
    assert replies_pose(["? 1E1,-.5,2", "3,4,5"]) == (10.0, -0.5, 2.0, 3.0, 4.0, 5.0)
    assert replies_pose(["? 1,2"]) is None


def test_a_pose_typed_in_two_parts_on_the_panel_gives_the_leg_table():
    machine = machine_with_basic(MachineConfig(peripherals=(RobotOptions(pps=400.0),)))
    session = ThesisRun("corrected", machine=machine)
    session.start()
    watcher = PoseWatcher(session, PROMPT)
    runner = Runner(LiveMachine(machine), views_for(machine, VIEWS), [watcher], boot=False)
    app = PanelApp(runner)

    def terminal() -> str:
        return app.query_one("#terminal").render().plain

    async def scenario():
        async with app.run_test(size=(120, 40)) as pilot:
            async def until(done, seconds=90):
                for _ in range(seconds * 20):
                    await pilot.pause(0.05)
                    if done():
                        return True
                return False
            assert await until(lambda: PROMPT in terminal())
            for key in ["1", "comma", "2", "enter"]:
                await pilot.press(key)
            assert await until(lambda: "??" in terminal())
            for key in ["2", "0", "comma", "0", "comma", "0", "comma", "0", "enter"]:
                await pilot.press(key)
            assert await until(lambda: "movement complete (PB4): yes" in terminal())
            assert " K leg  register  counter  length in" in terminal()
            assert "pose 1,2,20,0,0,0: MOVEMENT COMPLETE" in terminal()
            await pilot.press("ctrl+c")
    asyncio.run(scenario())
    runner.stop()
    assert [o.pose for o in watcher.outcomes] == [(1.0, 2.0, 20.0, 0.0, 0.0, 0.0)]
