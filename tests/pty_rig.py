"""`aim65` run interactively on a pseudo-terminal of a given size, for the front ends' tests."""
from __future__ import annotations

import fcntl
import os
import pty
import re
import select
import struct
import sys
import termios
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ANSI = re.compile(rb"\x1b(\[[0-9;?]*[ -/]*[@-~]|[78()][0-9A-Za-z]?|[=>])")


class PtySession:
    def __init__(self, argv, columns: int = 80, rows: int = 24, term: str = "xterm") -> None:
        self.pid, self.fd = pty.fork()
        if self.pid == 0:                                # the child: aim65 at a terminal
            os.chdir(REPO)
            fcntl.ioctl(0, termios.TIOCSWINSZ, struct.pack("HHHH", rows, columns, 0, 0))
            env = {**os.environ, "TERM": term}
            env.pop("COLUMNS", None)
            env.pop("LINES", None)
            os.execve(sys.executable, [sys.executable, "-m", "cli", *argv], env)
        self.out = b""

    @property
    def text(self) -> bytes:
        """What was written, escape sequences removed."""
        return ANSI.sub(b"", self.out)

    def read_until(self, marker: bytes, timeout: float = 60.0, plain: bool = True) -> bool:
        end = time.time() + timeout
        while time.time() < end:
            if marker in (self.text if plain else self.out):
                return True
            if select.select([self.fd], [], [], 0.05)[0]:
                try:
                    self.out += os.read(self.fd, 65536)
                except OSError:
                    break
        return marker in (self.text if plain else self.out)

    def wait_for(self, pattern: bytes, timeout: float = 60.0):
        """The first match of a regular expression in the text, once it is there (or None)."""
        end = time.time() + timeout
        while True:
            found = re.search(pattern, self.text)
            if found or time.time() >= end:
                return found
            self.read_until(b"\x00never", timeout=0.1)

    def send(self, data: bytes) -> None:
        os.write(self.fd, data)

    def type_slowly(self, data: bytes, gap: float = 0.05) -> None:
        for b in data:
            self.send(bytes([b]))
            time.sleep(gap)

    def finish(self, timeout: float = 10.0) -> int:
        """Ctrl-C (if still running after a moment), then the exit status."""
        end = time.time() + timeout
        interrupt_at = time.time() + 0.5
        while time.time() < end:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                break
            if interrupt_at and time.time() >= interrupt_at:
                interrupt_at = 0
                try:
                    self.send(b"\x03")
                except OSError:
                    pass
            if select.select([self.fd], [], [], 0.05)[0]:
                try:
                    self.out += os.read(self.fd, 65536)
                except OSError:
                    pass
        else:
            os.kill(self.pid, 9)
            _, status = os.waitpid(self.pid, 0)
        os.close(self.fd)
        return os.waitstatus_to_exitcode(status)
