#!/usr/bin/env python3
"""A Raspberry Pi line follower that speaks Fido's robot protocol (docs/robot-protocol.md).

On the Pi, over ssh or a local pipe:   fido serve --robot exec:"python3 pi_robot.py"
Or served on a TCP port:               python3 pi_robot.py --tcp 5000
                                       fido serve --robot tcp:raspberrypi.local:5000
Without a Pi (no gpiozero needed):     python3 pi_robot.py --dry-run

Hardware (BCM pin numbers, all options):
  motors   gpiozero Robot(left=(fwd, back), right=(fwd, back)) through an H-bridge
           (--left-pins 4,14 --right-pins 17,18); actuators `left`, `right` in [-1, 1], stop 0.
  sensors  one digital line sensor (gpiozero LineSensor, --line-pin 27): sensor `line` in [0, 1],
           1 = the line is under the sensor; or two (--left-line-pin and --right-line-pin):
           sensor `line` in [-1, 1], +1 = only the left one sees the line (it is to the left),
           -1 = only the right one, 0 = both or neither.
The motors stop when no line arrives for --watchdog-ms, when Fido sends {"stop":true} and when
the link closes. --tcp serves one client at a time and waits for the next when it leaves.
--dry-run prints the motor values to stderr and reads a simulated line sensor instead of GPIO.
--log FILE appends one JSON line per event, as examples/robots/line_robot.py does.
"""
import argparse, json, os, select, signal, socket, sys, time


def clamp(x, lo=-1.0, hi=1.0):
    return max(lo, min(hi, x))


class Gpio:
    """The real robot, through gpiozero (imported only here)."""
    def __init__(self, a, line_pins):
        from gpiozero import LineSensor, Robot
        self.robot = Robot(left=a.left_pins, right=a.right_pins)
        self.sensors = [LineSensor(pin) for pin in line_pins]

    def drive(self, left, right):
        self.robot.value = (left, right)

    def line_seen(self):
        return [bool(s.line_detected) for s in self.sensors]


class DryRun:
    """No GPIO: motor values go to stderr; the line drifts across the sensors as the robot turns."""
    def __init__(self, a, line_pins):
        self.x, self.count = 0.3, len(line_pins)   # the line's offset, + = to the robot's left

    def drive(self, left, right):
        print(f"gpio: left={left:+.2f} right={right:+.2f}", file=sys.stderr, flush=True)
        self.x = clamp(self.x - 0.1 * (right - left) + 0.02 * (left + right) / 2 * self.x)

    def line_seen(self):
        if self.count == 1:
            return [abs(self.x) < 0.2]
        return [0.0 <= self.x < 0.4, -0.4 < self.x < 0.0]


class PiRobot:
    def __init__(self, a):
        self.a = a
        self.pins = [a.line_pin] if a.left_line_pin is None else [a.left_line_pin, a.right_line_pin]
        self.hw = (DryRun if a.dry_run else Gpio)(a, self.pins)
        self.log_file = open(a.log, "a") if a.log else None
        self.stopped = True
        self.hw.drive(0.0, 0.0)

    def hello(self):
        self.log(event="hello")
        line = {"min": 0, "max": 1} if len(self.pins) == 1 else {"min": -1, "max": 1}
        wheel = {"min": -1, "max": 1, "stop": 0}
        return {"fido": 1, "name": self.a.name, "watchdog_ms": self.a.watchdog_ms,
                "sensors": [{"name": "line", **line}],
                "actuators": [{"name": "left", **wheel}, {"name": "right", **wheel}]}

    def sense(self):
        seen = self.hw.line_seen()
        return [1.0 if seen[0] else 0.0] if len(seen) == 1 else [float(seen[0]) - float(seen[1])]

    def act(self, values):
        left, right = (clamp(float(v)) for v in values)
        self.hw.drive(left, right)
        self.stopped = False
        self.log(event="act", motors=[left, right])

    def stop(self, why):
        if why == "watchdog" and self.stopped:
            return
        self.hw.drive(0.0, 0.0)
        self.stopped = True
        self.log(event="stop", motors=[0, 0], why=why)

    def log(self, **event):
        if self.log_file:
            self.log_file.write(json.dumps(event) + "\n")
            self.log_file.flush()


def serve(robot, read_fd, write):
    """One session on one link: hello, first sense, then a sense per act until the link closes."""
    def send(obj):
        write((json.dumps(obj, separators=(",", ":")) + "\n").encode())

    watchdog_s = robot.a.watchdog_ms / 1000
    buf, last_line = b"", time.monotonic()
    try:
        send(robot.hello())
        send({"sense": robot.sense()})
        while True:
            wait = last_line + watchdog_s - time.monotonic()
            if wait <= 0 or not select.select([read_fd], [], [], wait)[0]:
                robot.stop("watchdog")
                last_line = time.monotonic()
                continue
            chunk = os.read(read_fd, 65536)
            if not chunk:
                break
            *lines, buf = (buf + chunk).split(b"\n")
            for line in lines:
                last_line = time.monotonic()
                try:
                    msg = json.loads(line)
                except ValueError:
                    msg = None
                act = msg.get("act") if isinstance(msg, dict) else None
                if isinstance(act, list) and len(act) == 2 and \
                        all(type(v) in (int, float) for v in act):
                    robot.act(act)
                    send({"sense": robot.sense()})
                elif isinstance(msg, dict) and msg.get("stop") is True:
                    robot.stop("fido")
                elif line.strip():
                    print(f"pi_robot: ignoring {line[:80]!r}", file=sys.stderr)
    except (BrokenPipeError, ConnectionError):
        pass
    robot.stop("eof")


def write_all(fd):
    def write(data):
        while data:
            data = data[os.write(fd, data):]
    return write


def pins(text):
    return tuple(int(p) for p in text.split(","))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--left-pins", type=pins, default=(4, 14), help="left motor: forward,backward")
    p.add_argument("--right-pins", type=pins, default=(17, 18), help="right motor: fwd,backward")
    p.add_argument("--line-pin", type=int, default=27, help="the single line sensor's pin")
    p.add_argument("--left-line-pin", type=int, help="two sensors: the left one's pin")
    p.add_argument("--right-line-pin", type=int, help="two sensors: the right one's pin")
    p.add_argument("--name", default="pi-robot", help="the name in the hello")
    p.add_argument("--watchdog-ms", type=int, default=1000, help="stop after this much silence")
    p.add_argument("--tcp", type=int, metavar="PORT", help="serve on this TCP port (0: any free)")
    p.add_argument("--host", default="0.0.0.0", help="the address --tcp listens on")
    p.add_argument("--dry-run", action="store_true", help="no GPIO: print to stderr instead")
    p.add_argument("--log", metavar="FILE", help="append one JSON line per event to FILE")
    a = p.parse_args()
    if (a.left_line_pin is None) != (a.right_line_pin is None):
        p.error("--left-line-pin and --right-line-pin go together")
    robot = PiRobot(a)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))   # so that `finally` stops the motors
    try:
        run(robot, a)
    finally:
        robot.hw.drive(0.0, 0.0)


def run(robot, a):
    if a.tcp is None:
        serve(robot, sys.stdin.fileno(), write_all(sys.stdout.fileno()))
        return
    server = socket.create_server((a.host, a.tcp), backlog=1)
    print(f"pi_robot: listening on {a.host}:{server.getsockname()[1]}", file=sys.stderr, flush=True)
    while True:
        conn, peer = server.accept()
        print(f"pi_robot: client {peer[0]}:{peer[1]}", file=sys.stderr, flush=True)
        with conn:
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            serve(robot, conn.fileno(), conn.sendall)


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:
        pass
