"""ClothPhysics in a worker process of its own, one per scene: why and how.

Why: PyBullet 3.2.7's cloth self-collision leaves process-wide state behind. Two identical scenes run one
after the other in one process diverge as soon as cloth touches cloth (measured: identical until the
first self-contact, different after), while the same scene in two fresh processes is bit-identical. A
benchmark running thousands of episodes per process would then depend on episode order. A fresh
interpreter per scene makes every episode reproducible on its own, costs about 0.3-0.5 s to start, and
lets the caller kill a stalled solve instead of hanging.

How: `python -m clasp_cli.sim.worker READ_FD WRITE_FD`; requests and replies are pickled over two pipes
(multiprocessing.connection framing), never over stdout, where PyBullet's C code prints.
"""

from __future__ import annotations

import os
import subprocess
import sys
from multiprocessing.connection import Connection
from pathlib import Path

from clasp_cli.sim.physics import ClothPhysics, PhysicsSetup, make_physics

BASE_TIMEOUT = 120.0  # seconds for any call, plus PER_STEP for each step it asks for
PER_STEP = 1.0  # a healthy step takes 3-50 ms; an exploding one is stopped by the guard after one


class EngineDied(RuntimeError):
    """The worker process exited or stalled; the message says how."""


class RemoteEngine:
    """The parent's handle on a worker: `call(method, *args)` runs ClothPhysics.method there."""

    def __init__(self, setup: PhysicsSetup):
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        env = dict(os.environ)
        package_root = str(Path(__file__).resolve().parents[2])
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH", "")) if p)
        try:
            self._process: subprocess.Popen[bytes] | None = subprocess.Popen(
                [sys.executable, "-m", "clasp_cli.sim.worker", str(to_child_r), str(from_child_w)],
                pass_fds=(to_child_r, from_child_w),
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                env=env,
            )
        finally:
            os.close(to_child_r)
            os.close(from_child_w)
        self._send = Connection(to_child_w, readable=False)
        self._recv = Connection(from_child_r, writable=False)
        self.first = self.call("__init__", setup)

    def call(self, method: str, *args, steps: int = 0):
        """Run one ClothPhysics method in the worker; its exceptions are re-raised here."""
        if self._process is None:
            raise EngineDied("the simulation process has been closed")
        try:
            self._send.send((method, args))
            if not self._recv.poll(BASE_TIMEOUT + PER_STEP * steps):
                self.close()
                raise EngineDied(f"the simulation process did not answer {method} in time (stalled solve)")
            ok, value = self._recv.recv()
        except (EOFError, OSError, BrokenPipeError) as exc:
            code = self._process.poll() if self._process is not None else None
            self.close()
            raise EngineDied(f"the simulation process died during {method} (exit code {code})") from exc
        if not ok:
            raise value
        return value

    def close(self) -> None:
        process, self._process = getattr(self, "_process", None), None
        if process is None:
            return
        try:
            self._send.send(("close", ()))
        except OSError:
            pass
        for conn in (self._send, self._recv):
            conn.close()
        try:
            process.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def serve(read_fd: int, write_fd: int) -> None:
    """The worker's loop: build ClothPhysics from the first request, then answer calls until close."""
    requests, replies = Connection(read_fd, writable=False), Connection(write_fd, readable=False)
    physics: ClothPhysics | None = None
    while True:
        try:
            method, args = requests.recv()
        except EOFError:
            break
        if method == "close":
            break
        try:
            if method == "__init__":
                physics = make_physics(*args)
                value = physics.snapshot()
            else:
                value = getattr(physics, method)(*args)
            replies.send((True, value))
        except Exception as exc:  # noqa: BLE001 - every error goes back to the caller, who re-raises it
            replies.send((False, exc))
    if physics is not None:
        physics.close()


if __name__ == "__main__":
    serve(int(sys.argv[1]), int(sys.argv[2]))
