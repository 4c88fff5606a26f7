"""Two emulated USB-CAN (slcan / Lawicel) adapters on one emulated CAN bus.

A host cannot talk slcan to another host directly: each end expects a device that answers
the open sequence (C, S<n>, O) and turns CAN frames into ASCII lines. This bridge plays
both devices on pseudo-terminals: the SDK opens one pty, python-can's slcan interface the
other. Frames are forwarded only while both adapters are open at the same bitrate code, as
two controllers at different bitrates would not hear each other.
"""

import os
import select
import threading
import tty


class SlcanAdapterPair:
    def __init__(self):
        self._ends = []
        for _ in range(2):
            master, slave = os.openpty()
            tty.setraw(slave)
            self._ends.append({"fd": master, "slave": slave, "path": os.ttyname(slave),
                               "buf": b"", "open": False, "bitrate_code": None})
        self.commands = ([], [])  # every command line each side sent, in order
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    @property
    def host_path(self):
        return self._ends[0]["path"]

    @property
    def peer_path(self):
        return self._ends[1]["path"]

    def bitrate_code(self, side):
        return self._ends[side]["bitrate_code"]

    def close(self):
        self._stop.set()
        self._thread.join(timeout=2)
        for e in self._ends:
            os.close(e["fd"])
            os.close(e["slave"])

    def _reply(self, side, data):
        try:
            os.write(self._ends[side]["fd"], data)
        except OSError:
            pass

    def _handle(self, side, line):
        end, other = self._ends[side], self._ends[1 - side]
        if not line:
            return
        kind = line[:1]
        if kind in (b"t", b"T", b"r", b"R"):
            if end["open"] and other["open"] and end["bitrate_code"] == other["bitrate_code"]:
                self._reply(1 - side, line + b"\r")
            return
        self.commands[side].append(line.decode("ascii", "replace"))
        if kind == b"S" and len(line) == 2 and b"0" <= line[1:2] <= b"8" and not end["open"]:
            end["bitrate_code"] = line[1:2].decode()
        elif kind == b"S":
            self._reply(side, b"\x07")
            return
        elif kind in (b"O", b"L"):
            end["open"] = end["bitrate_code"] is not None
            if not end["open"]:
                self._reply(side, b"\x07")
                return
        elif kind == b"C":
            end["open"] = False
        elif kind == b"V":
            self._reply(side, b"V1013\r")
            return
        elif kind == b"N":
            self._reply(side, b"NA123\r")
            return
        elif kind == b"F":
            self._reply(side, b"F00\r")
            return
        self._reply(side, b"\r")

    def _run(self):
        fds = [e["fd"] for e in self._ends]
        while not self._stop.is_set():
            ready, _, _ = select.select(fds, [], [], 0.05)
            for fd in ready:
                side = fds.index(fd)
                try:
                    data = os.read(fd, 4096)
                except OSError:
                    continue
                end = self._ends[side]
                end["buf"] += data
                while b"\r" in end["buf"]:
                    line, end["buf"] = end["buf"].split(b"\r", 1)
                    self._handle(side, line.strip(b"\n"))
