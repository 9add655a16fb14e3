#!/usr/bin/env python3
"""A fake Arduino for tests: examples/robots/arduino/fido_robot/fido_robot.ino on a pseudo-terminal.

    python3 examples/robots/fake_arduino.py --log /tmp/arduino.log   # prints e.g. /dev/pts/7
    fido serve --robot serial:/dev/pts/7

It opens a pty pair, prints the slave's path as its first line on stdout, and speaks on the master
side exactly what the sketch sends: the same hello bytes, {"sense":[<integer light>]}\\n after each
act, the same 96-byte line buffer (a longer line is dropped up to its newline, \\r is ignored), the
same 500 ms watchdog (no byte for that long: the motors stop). The light value rises while both
motors go forward (a lamp ahead) and sinks slowly otherwise.

Connections. The fake closes its own slave fd, so the master sees a hang-up (POLLHUP; a read
gives EIO) whenever nobody has the port open. When the port is opened it acts like an Arduino
resetting: it waits --boot-ms, drops what arrived meanwhile, sends hello and the first sense.
When the port is closed again the motors stop (logged with why "eof") and the fake exits with
status 0, or with --stay waits for the next open (a reconnect) and "resets" again. It also exits
after --idle-exit seconds without an open or a byte. --log FILE appends one JSON line per event,
as line_robot.py does: {"event":"hello"}, {"event":"act","motors":[l,r]},
{"event":"stop","motors":[0,0],"why":"fido"|"watchdog"|"eof"}.
"""
import argparse, json, os, re, select, sys, time, tty

# Keep these identical to fido_robot.ino (the tests compare them with its source).
HELLO_JSON = ('{"fido":1,"name":"arduino","watchdog_ms":500,"sensors":[{"name":"light","min":0,'
              '"max":1023}],"actuators":[{"name":"left","min":-1,"max":1,"stop":0},'
              '{"name":"right","min":-1,"max":1,"stop":0}]}')
SENSE_PREFIX, SENSE_SUFFIX = '{"sense":[', ']}\n'
LINE_BYTES = 96
WATCHDOG_MS = 500

# What avr-libc's strtod accepts at the start of a string (after spaces).
NUMBER = re.compile(rb"\s*([-+]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|inf(?:inity)?|nan))", re.I)


def strtod(s, pos):
    """Like strtod(s + pos, &end): (value, end), or (None, pos) when no number is there."""
    m = NUMBER.match(s, pos)
    return (float(m.group(1)), m.end()) if m else (None, pos)


def parse_act(line):
    """The sketch's parseAct: find "act", then '[', then two numbers separated by a comma."""
    p = line.find(b'"act"')
    p = line.find(b"[", p) if p >= 0 else -1
    if p < 0:
        return None
    a, end = strtod(line, p + 1)
    if a is None:
        return None
    while line[end:end + 1] == b" ":
        end += 1
    if line[end:end + 1] != b",":
        return None
    b, _ = strtod(line, end + 1)
    return None if b is None else (a, b)


def motor(v):
    """The sketch's setMotor clamping: NaN is 0, then [-1, 1]."""
    return 0.0 if v != v else max(-1.0, min(1.0, v))


class FakeArduino:
    def __init__(self, master, log_file):
        self.master, self.log_file = master, log_file
        self.light, self.moving = 300, False

    def log(self, **event):
        if self.log_file:
            self.log_file.write(json.dumps(event) + "\n")
            self.log_file.flush()

    def write(self, text):
        data = text.encode()
        while data:
            data = data[os.write(self.master, data):]

    def boot(self):
        self.line, self.overflow, self.last_byte = b"", False, time.monotonic()
        self.write(HELLO_JSON + "\n")
        self.log(event="hello")
        self.send_sense()

    def send_sense(self):
        self.write(f"{SENSE_PREFIX}{self.light}{SENSE_SUFFIX}")

    def stop(self, why):
        self.moving = False
        self.log(event="stop", motors=[0, 0], why=why)

    def feed(self, data):
        """The sketch's loop(), one byte at a time."""
        self.last_byte = time.monotonic()
        for c in data:
            if c == 0x0A:
                if not self.overflow:
                    self.handle_line(self.line)
                self.line, self.overflow = b"", False
            elif c == 0x0D:
                pass
            elif len(self.line) < LINE_BYTES:
                self.line += bytes([c])
            else:
                self.overflow = True

    def handle_line(self, line):
        act = parse_act(line)
        if act is not None:
            left, right = motor(act[0]), motor(act[1])
            self.moving = True
            self.log(event="act", motors=[left, right])
            if left > 0 and right > 0:
                self.light = min(1023, self.light + round(60 * min(left, right)))
            else:
                self.light = max(0, self.light - 10)
            self.send_sense()
        elif b'"stop"' in line:
            self.stop("fido")

    def watchdog(self):
        if self.moving and time.monotonic() - self.last_byte >= WATCHDOG_MS / 1000:
            self.stop("watchdog")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--log", metavar="FILE", help="append one JSON line per event to FILE")
    p.add_argument("--idle-exit", type=float, default=30, metavar="SECONDS",
                   help="exit after this long without an open or a byte (default 30)")
    p.add_argument("--boot-ms", type=int, default=200, help="the 'reset' delay after an open")
    p.add_argument("--stay", action="store_true", help="after a close, wait for the next open")
    a = p.parse_args()
    master, slave = os.openpty()
    tty.setraw(slave)                            # raw 8-bit, no echo; kept across opens
    print(os.ttyname(slave), flush=True)
    os.close(slave)                              # so that an open and a close can be seen
    board = FakeArduino(master, open(a.log, "a") if a.log else None)
    poll = select.poll()
    poll.register(master, select.POLLIN)
    last_traffic, connected = time.monotonic(), False
    while time.monotonic() - last_traffic < a.idle_exit:
        events = poll.poll(20 if not connected else 50)
        hung_up = any(ev & select.POLLHUP for _, ev in events)
        if not connected:
            if hung_up:
                time.sleep(0.02)                 # nobody has the port open yet
                continue
            time.sleep(a.boot_ms / 1000)         # opened: the board "resets"
            try:
                while poll.poll(0) and not any(ev & select.POLLHUP for _, ev in poll.poll(0)):
                    os.read(master, 4096)        # bytes sent during the reset are lost
            except OSError:
                pass
            connected, last_traffic = True, time.monotonic()
            try:
                board.boot()
            except OSError:
                pass                             # closed again already; seen below
            continue
        data = b""
        if events:
            try:
                data = os.read(master, 4096)
            except OSError:                      # EIO: the other side closed the port
                data = b""
        if events and not data:
            board.stop("eof")
            connected = False
            if not a.stay:
                return
            continue
        if data:
            last_traffic = time.monotonic()
            try:
                board.feed(data)
            except OSError:
                pass                             # a write failed: the port closed
        board.watchdog()
    if board.moving:
        board.stop("watchdog")


if __name__ == "__main__":
    main()
