"""The front panel, driven headless through Textual's own pilot (App.run_test): keys in,
the LED display, the printer tape, the terminal, the pins and the legs out, at 80x24 and
120x40."""
import asyncio

import pytest

from aim65.config import MachineConfig
from aim65.frontend.live import LiveMachine
from aim65.frontend.panel.app import PanelApp
from aim65.frontend.panel.model import Runner
from aim65.frontend.views import views_for
from basic.session import machine_with_basic
from cli.frontend import VIEWS
from peripherals.robot import RobotOptions


def panel(enter_basic=False, pps=4.0):
    machine = machine_with_basic(MachineConfig(peripherals=(RobotOptions(pps=pps),)))
    live = LiveMachine(machine, enter_basic=enter_basic)
    runner = Runner(live, views_for(machine, VIEWS))
    return machine, runner, PanelApp(runner)


def shown(app, selector) -> str:
    """The text a part of the panel shows now."""
    return app.query_one(selector).render().plain


async def until(pilot, done, timeout=60.0):
    for _ in range(int(timeout / 0.05)):
        await pilot.pause(0.05)
        if done():
            return True
    return False


async def typed(pilot, keys):
    for key in keys:
        await pilot.press(key)


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
def test_keys_in_display_terminal_and_printer_out(size):
    machine, runner, app = panel()

    async def scenario():
        async with app.run_test(size=size) as pilot:
            assert await until(pilot, lambda: "<" in shown(app, "#led"))
            await typed(pilot, ["m", "0", "2", "0", "0", "enter"])      # lowercase: caps lock
            assert await until(pilot, lambda: shown(app, "#led").startswith(
                "< M > = 0 2 0 0 · 0 0 · 0 0 · 0 0 · 0 0"))
            assert await until(pilot, lambda: "<M>=0200 00 00 00 00" in shown(app, "#terminal"))
            assert await until(pilot, lambda: "<M>=0200 00 00 00 00" in shown(app, "#tape"))
            assert "ROCKWELL AIM 65" in shown(app, "#tape")
            legend = shown(app, "#legend")
            assert "RUN" in legend and "CAPS" in legend and "printer on" in legend
            assert "[=F1" in legend and "\\=PRINT" in legend and "`=LF" in legend
            assert "F5 RESET" in legend
            # every part fits: six legs and the pins at 80x24 too
            rows = shown(app, "#machine").split("\n")
            assert rows[0].startswith("user VIA  PA 11111111")
            assert [r.split()[0] for r in rows[2:8]] == ["0", "1", "2", "3", "4", "5"]
            await pilot.press("ctrl+c")
        await asyncio.sleep(0)
    asyncio.run(scenario())
    runner.stop()


def test_keys_the_aim_lacks_are_said_f7_is_the_caps_lock_ctrl_backslash_ctrl_print():
    machine, runner, app = panel()

    async def scenario():
        async with app.run_test(size=(80, 24)) as pilot:
            assert await until(pilot, lambda: "<" in shown(app, "#led"))
            await pilot.press("tilde")
            notice = "the AIM has no key for '~': not typed"
            assert await until(pilot, lambda: notice in shown(app, "#legend"))
            await pilot.press("f7")
            assert await until(pilot, lambda: "caps off" in shown(app, "#legend"))
            await pilot.press("ctrl+backslash")                              # CTRL-PRINT
            assert await until(pilot, lambda: "printer off" in shown(app, "#legend"))
            await pilot.press("tab")
            assert await until(pilot, lambda: "the AIM has no Tab key" in shown(app, "#legend"))
            await pilot.press("ctrl+c")
    asyncio.run(scenario())
    runner.stop()


def test_f5_resets_and_n_stops_with_a_notice():
    machine, runner, app = panel()

    async def scenario():
        async with app.run_test(size=(80, 24)) as pilot:
            assert await until(pilot, lambda: "<" in shown(app, "#led"))
            await pilot.press("N")
            assert await until(pilot, lambda: "no memory" in shown(app, "#terminal"))
            assert runner.snapshot.state == "stopped: no memory at $D000"
            await pilot.press("f5")
            assert await until(pilot, lambda: shown(app, "#tape").count("ROCKWELL AIM 65") == 2)
            assert await until(pilot, lambda: runner.snapshot.state == "waiting for a key")
            await pilot.press("ctrl+c")
    asyncio.run(scenario())
    runner.stop()


def test_the_legs_move_live_on_the_panel():
    # BASIC loads register 0 with 64 (PA = 64, the select from 7 to 0): leg 0 runs out to
    # 15.5 + 64/32 = 17.5 in while the others stay
    machine, runner, app = panel(enter_basic=True, pps=20.0)
    seen = []

    def leg0() -> str:
        rows = shown(app, "#machine").split("\n")
        seen.append(rows[2])
        return rows[2]

    async def scenario():
        async with app.run_test(size=(80, 24)) as pilot:
            assert await until(pilot, lambda: "MEMORY SIZE?" in shown(app, "#terminal"))
            await typed(pilot, ["enter", "enter"])
            assert await until(pilot, lambda: "V1.1" in shown(app, "#terminal"))
            line = "POKE 40963,255:POKE 40962,239:POKE 40961,64:POKE 40960,7:POKE 40960,0"
            names = {" ": "space", ",": "comma", ":": "colon"}
            await typed(pilot, [names.get(c, c) for c in line] + ["enter"])
            there = ["0", "=", "64", "64", "17.50"]
            done = await until(pilot, lambda: leg0().split()[:5] == there, timeout=30)
            assert done, (shown(app, "#machine"), shown(app, "#terminal"))
            assert any(" + " in row for row in seen)                  # moving out on the way
            final = leg0().split()
            assert final[:5] == ["0", "=", "64", "64", "17.50"]
            assert "█" in final[5]
            assert shown(app, "#machine").split("\n")[3].split()[:5] == ["1", "=", "0", "0", "15.50"]
            assert "movement complete: 1" in shown(app, "#machine")
            await pilot.press("ctrl+c")
    asyncio.run(scenario())
    runner.stop()
