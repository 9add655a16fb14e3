#!/usr/bin/env python3
"""Tests of the example robots and of tests/robots/bad_robot.py, without Fido.

    python3 -m unittest tests/robots/test_examples.py      or      python3 tests/robots/test_examples.py -v

Each program is run as a subprocess and spoken to as Fido would (docs/robot-protocol.md).
"""
import ast, json, math, os, random, re, select, shutil, socket, subprocess, sys, tempfile, time, tty
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ROBOTS = os.path.join(ROOT, "examples", "robots")
LINE_ROBOT = os.path.join(ROBOTS, "line_robot.py")
PI_ROBOT = os.path.join(ROBOTS, "pi_robot.py")
FAKE_ARDUINO = os.path.join(ROBOTS, "fake_arduino.py")
SKETCH = os.path.join(ROBOTS, "arduino", "fido_robot", "fido_robot.ino")
BAD_ROBOT = os.path.join(ROOT, "tests", "robots", "bad_robot.py")


class Link:
    """Fido's end of a link: a file descriptor to read lines from and a write function."""

    def __init__(self, fd, write):
        self.fd, self.write, self.buf = fd, write, b""

    def readline(self, timeout=5.0):
        """The next line with its newline; b"" at EOF; None when none came within timeout."""
        deadline = time.monotonic() + timeout
        while b"\n" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.fd], [], [], left)[0]:
                return None
            try:
                chunk = os.read(self.fd, 1 << 20)
            except OSError:                      # EIO from a pty whose other side closed
                chunk = b""
            if not chunk:
                return b""
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return line + b"\n"

    def recv(self, timeout=5.0):
        line = self.readline(timeout)
        if not line:
            raise AssertionError(f"no line from the robot (got {line!r})")
        return json.loads(line)

    def send(self, obj):
        self.write((json.dumps(obj) + "\n").encode())

    def quiet_for(self, seconds):
        """True when no line (and no partial line) arrives for `seconds`."""
        return self.readline(seconds) is None and not self.buf


class RobotTestCase(unittest.TestCase):
    def tmp(self, name):
        d = tempfile.mkdtemp(prefix="fido-robot-test-")
        self.addCleanup(shutil.rmtree, d, True)
        return os.path.join(d, name)

    def spawn(self, *args, env=None):
        """Start a program; returns (process, Link over its stdin/stdout, stderr file path)."""
        err_path = self.tmp("stderr.txt")
        with open(err_path, "wb") as err:
            p = subprocess.Popen([sys.executable, *args], stdin=subprocess.PIPE,
                                 stdout=subprocess.PIPE, stderr=err, bufsize=0, env=env)
        self.addCleanup(self.finish, p)

        def write(data):
            p.stdin.write(data)
        return p, Link(p.stdout.fileno(), write), err_path

    @staticmethod
    def finish(p):
        if p.poll() is None:
            p.kill()
        p.wait()
        for f in (p.stdin, p.stdout):
            if f:
                try:
                    f.close()
                except OSError:
                    pass

    def read_log(self, path):
        if not os.path.exists(path):
            return []
        with open(path) as f:
            return [json.loads(line) for line in f]

    def wait_for(self, predicate, timeout=3.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            value = predicate()
            if value:
                return value
            time.sleep(0.02)
        return predicate()

    def check_hello(self, hello):
        """The hello's rules from docs/robot-protocol.md."""
        def check_name(name):
            self.assertIsInstance(name, str)
            self.assertTrue(0 < len(name.encode()) <= 64, name)

        def finite(x):
            return type(x) in (int, float) and math.isfinite(x)

        self.assertIsInstance(hello, dict)
        self.assertIs(type(hello.get("fido")), int)
        self.assertEqual(hello["fido"], 1)
        check_name(hello.get("name"))
        for key, most in (("sensors", 64), ("actuators", 16)):
            items = hello.get(key)
            self.assertIsInstance(items, list, key)
            self.assertTrue(1 <= len(items) <= most, key)
            for item in items:
                check_name(item.get("name"))
                self.assertTrue(finite(item.get("min")) and finite(item.get("max")), item)
                self.assertLess(item["min"], item["max"])
                if key == "actuators":
                    self.assertTrue(finite(item.get("stop", 0)), item)
        if "watchdog_ms" in hello:
            self.assertIs(type(hello["watchdog_ms"]), int)
            self.assertTrue(1 <= hello["watchdog_ms"] <= 3600000)

    def check_sense(self, msg, hello):
        self.assertEqual(set(msg) - {"reward"}, {"sense"}, msg)
        values = msg["sense"]
        self.assertEqual(len(values), len(hello["sensors"]), msg)
        for v, s in zip(values, hello["sensors"]):
            self.assertTrue(type(v) in (int, float) and math.isfinite(v), msg)
            self.assertTrue(s["min"] <= v <= s["max"], (msg, s))
        if "reward" in msg:
            self.assertTrue(-1 <= msg["reward"] <= 1, msg)
        return values


# ---------------------------------------------------------------------------------------------
class LineRobotTest(RobotTestCase):
    def start(self, *args):
        p, link, err = self.spawn(LINE_ROBOT, *args)
        hello = link.recv()
        self.check_hello(hello)
        first = link.recv()
        self.check_sense(first, hello)
        return p, link, hello, first["sense"], err

    def test_hello(self):
        _, _, hello, _, _ = self.start()
        self.assertEqual(hello["name"], "line-robot")
        self.assertEqual(hello["watchdog_ms"], 1000)
        self.assertEqual([s["name"] for s in hello["sensors"]], ["offset", "heading"])
        self.assertEqual([a["name"] for a in hello["actuators"]], ["left", "right"])
        for a in hello["actuators"]:
            self.assertEqual((a["min"], a["max"], a["stop"]), (-1, 1, 0))
        _, _, hello, _, _ = self.start("--watchdog-ms", "250")
        self.assertEqual(hello["watchdog_ms"], 250)

    def test_one_sense_per_act_and_none_per_stop(self):
        _, link, hello, _, _ = self.start()
        for i in range(20):
            link.send({"act": [0.5, 0.3 if i % 2 else 0.7], "extra": "ignored"})
            self.check_sense(link.recv(), hello)
            self.assertTrue(link.quiet_for(0.01))
        link.send({"stop": True})
        self.assertTrue(link.quiet_for(0.2))
        link.send({"act": [0.1, 0.1]})           # steps go on after a stop
        self.check_sense(link.recv(), hello)
        self.assertTrue(link.quiet_for(0.1))

    def test_values_stay_in_range(self):
        _, link, hello, _, _ = self.start("--seed", "7", "--self-reward", "--trial-steps", "25")
        rng = random.Random(3)
        rewards = set()
        for _ in range(500):
            link.send({"act": [rng.uniform(-1, 1), rng.uniform(-1, 1)]})
            msg = link.recv()
            self.check_sense(msg, hello)
            rewards.add(msg["reward"] > 0)
        self.assertEqual(rewards, {True, False})   # both kinds occur

    def drive(self, seed, policy, steps=40):
        _, link, hello, sense, _ = self.start("--seed", str(seed))
        offsets = [abs(sense[0])]
        for _ in range(steps):
            link.send({"act": policy(*sense)})
            sense = self.check_sense(link.recv(), hello)
            offsets.append(abs(sense[0]))
        return offsets

    def test_steering_finds_the_line_and_standing_still_does_not(self):
        def steer(offset, heading):
            turn = 1.5 * (offset - heading)      # head toward the line, then along it
            return [max(-1, min(1, 0.8 - turn)), max(-1, min(1, 0.8 + turn))]

        for seed in (1, 2, 3, 4, 5):
            offsets = self.drive(seed, steer)
            self.assertGreaterEqual(offsets[0], 0.3, seed)
            self.assertLess(min(offsets), 0.1, (seed, offsets))
            zero = self.drive(seed, lambda o, h: [0, 0])
            self.assertGreaterEqual(min(zero), 0.3, (seed, zero))

    def test_self_reward_away_in_place_and_lost(self):
        _, link, hello, sense, _ = self.start("--self-reward", "--seed", "2")
        away = 1 if sense[0] > 0 else -1         # line on the left: turning right is away
        for _ in range(4):                       # turning in place: |offset| stays, reward 0
            link.send({"act": [away, -away]})
            msg = link.recv()
            self.assertEqual(msg["reward"], 0.0)
            self.assertEqual(msg["sense"][0], sense[0])
        got = []
        for _ in range(40):                      # drive away until the line is lost
            link.send({"act": [1, 1]})
            msg = link.recv()
            self.check_sense(msg, hello)
            got.append(msg["reward"])
            if msg["reward"] == -1.0:
                break
        self.assertEqual(got[-1], -1.0, got)     # lost the line: the bumper's -1
        self.assertGreaterEqual(len(got), 3)
        self.assertTrue(all(-0.9 <= r <= -0.5 for r in got[:-1]), got)
        self.assertGreaterEqual(abs(msg["sense"][0]), 0.3)   # put down again: a new trial
        self.assertLessEqual(abs(msg["sense"][0]), 0.9)

    def test_reward_for_approaching(self):
        _, link, hello, sense, _ = self.start("--self-reward", "--seed", "3")
        offset, heading = sense
        got = []
        for _ in range(10):
            turn = 1.5 * (offset - heading)
            link.send({"act": [max(-1, min(1, 0.8 - turn)), max(-1, min(1, 0.8 + turn))]})
            msg = link.recv()
            (offset, heading), reward = msg["sense"], msg["reward"]
            got.append(reward)
        self.assertTrue(all(0.5 <= r <= 1 for r in got[-5:]), got)

    def test_watchdog_stops_the_motors(self):
        log = self.tmp("line.log")
        _, link, hello, _, _ = self.start("--watchdog-ms", "200", "--log", log)
        self.assertEqual(hello["watchdog_ms"], 200)
        link.send({"act": [0.9, 0.9]})
        link.recv()
        t = time.monotonic()
        time.sleep(0.1)
        events = self.read_log(log)
        if time.monotonic() - t < 0.18:          # (unless this machine is too busy to tell)
            self.assertEqual(events[-1], {"event": "act", "motors": [0.9, 0.9]})
        stop = {"event": "stop", "motors": [0, 0], "why": "watchdog"}
        self.assertTrue(self.wait_for(lambda: self.read_log(log)[-1] == stop, 0.5))
        time.sleep(0.3)                          # standing still: it fires once
        self.assertEqual([e for e in self.read_log(log) if e.get("why") == "watchdog"], [stop])
        self.assertTrue(link.quiet_for(0.01))    # the watchdog writes nothing to Fido
        link.send({"act": [0.2, 0.2]})           # and the robot still answers
        self.check_sense(link.recv(), hello)

    def test_stop_eof_and_log(self):
        log = self.tmp("line.log")
        p, link, _, _, _ = self.start("--log", log)
        link.send({"act": [0.25, -0.5]})
        link.recv()
        link.send({"stop": True})
        self.assertTrue(link.quiet_for(0.1))
        p.stdin.close()
        self.assertEqual(p.wait(timeout=3), 0)
        self.assertEqual(link.readline(1), b"")
        self.assertEqual(self.read_log(log), [
            {"event": "hello"},
            {"event": "act", "motors": [0.25, -0.5]},
            {"event": "stop", "motors": [0, 0], "why": "fido"},
            {"event": "stop", "motors": [0, 0], "why": "eof"}])

    def test_odd_lines_are_reported_and_skipped(self):
        p, link, hello, _, err = self.start()
        link.write(b"not json\n[1,2]\n{\"hello\":1}\n{\"act\":[1]}\n")
        self.assertTrue(link.quiet_for(0.2))
        link.write(b'{"act":[0.5,0.5]}\r\n')
        self.check_sense(link.recv(), hello)
        p.stdin.close()
        p.wait(timeout=3)
        with open(err) as f:
            self.assertEqual(len(f.read().strip().splitlines()), 4)


# ---------------------------------------------------------------------------------------------
class PiRobotTest(RobotTestCase):
    def no_gpiozero_env(self):
        """An environment in which importing gpiozero fails, so that --dry-run must not."""
        d = os.path.dirname(self.tmp("gpiozero.py"))
        with open(os.path.join(d, "gpiozero.py"), "w") as f:
            f.write("raise ImportError('no GPIO in the tests')\n")
        return dict(os.environ, PYTHONPATH=d)

    def test_dry_run_over_stdin(self):
        log = self.tmp("pi.log")
        p, link, err = self.spawn(PI_ROBOT, "--dry-run", "--log", log, env=self.no_gpiozero_env())
        hello = link.recv()
        self.check_hello(hello)
        self.assertEqual(hello["sensors"], [{"name": "line", "min": 0, "max": 1}])
        self.assertEqual([a["name"] for a in hello["actuators"]], ["left", "right"])
        self.check_sense(link.recv(), hello)
        for act in ([0.5, 0.5], [-1, 1], [1, -1], [0.3, 0.3]):
            link.send({"act": act})
            value, = self.check_sense(link.recv(), hello)
            self.assertIn(value, (0, 1))
        self.assertTrue(link.quiet_for(0.1))
        p.stdin.close()
        self.assertEqual(p.wait(timeout=3), 0)
        with open(err) as f:
            self.assertIn("gpio: left=+0.50 right=+0.50", f.read())
        self.assertEqual(self.read_log(log)[-1]["why"], "eof")

    def test_without_dry_run_it_needs_gpiozero(self):
        p, link, err = self.spawn(PI_ROBOT, env=self.no_gpiozero_env())
        self.assertNotEqual(p.wait(timeout=3), 0)
        with open(err) as f:
            self.assertIn("no GPIO in the tests", f.read())

    def test_two_line_sensors(self):
        _, link, _ = self.spawn(PI_ROBOT, "--dry-run", "--left-line-pin", "5",
                                "--right-line-pin", "6")
        hello = link.recv()
        self.check_hello(hello)
        self.assertEqual(hello["sensors"], [{"name": "line", "min": -1, "max": 1}])
        seen = {self.check_sense(link.recv(), hello)[0]}
        for act in [[-1, 1]] * 3 + [[1, -1]] * 9:
            link.send({"act": act})
            seen.add(self.check_sense(link.recv(), hello)[0])
        self.assertTrue(seen <= {-1, 0, 1} and len(seen) >= 2, seen)

    def test_watchdog(self):
        log = self.tmp("pi.log")
        _, link, _ = self.spawn(PI_ROBOT, "--dry-run", "--watchdog-ms", "150", "--log", log)
        self.assertEqual(link.recv()["watchdog_ms"], 150)
        link.recv()
        link.send({"act": [1, 1]})
        link.recv()
        self.assertTrue(self.wait_for(
            lambda: self.read_log(log)[-1].get("why") == "watchdog", 0.6))

    def test_dry_run_over_tcp_with_reconnect(self):
        log = self.tmp("pi.log")
        p, _, err = self.spawn(PI_ROBOT, "--dry-run", "--tcp", "0", "--host", "127.0.0.1",
                               "--log", log)

        def port():
            with open(err) as f:
                m = re.search(r"listening on 127\.0\.0\.1:(\d+)", f.read())
            return m and int(m.group(1))
        tcp_port = self.wait_for(port)
        self.assertTrue(tcp_port)
        for _ in range(2):                       # one client, then the next
            with socket.create_connection(("127.0.0.1", tcp_port), timeout=5) as s:
                link = Link(s.fileno(), s.sendall)
                hello = link.recv()
                self.check_hello(hello)
                self.check_sense(link.recv(), hello)
                link.send({"act": [0.4, 0.6]})
                self.check_sense(link.recv(), hello)
                self.assertTrue(link.quiet_for(0.05))
            self.assertTrue(self.wait_for(lambda: self.read_log(log)[-1].get("why") == "eof"))
        self.assertIsNone(p.poll())              # still serving
        self.assertEqual([e["event"] for e in self.read_log(log)],
                         ["hello", "act", "stop", "hello", "act", "stop"])


# ---------------------------------------------------------------------------------------------
def sketch_constants():
    """HELLO_JSON, SENSE_PREFIX, SENSE_SUFFIX, LINE_BYTES, WATCHDOG_MS from fido_robot.ino."""
    with open(SKETCH) as f:
        source = f.read()
    out = {}
    for name in ("HELLO_JSON", "SENSE_PREFIX", "SENSE_SUFFIX"):
        m = re.search(r'^#define %s ("(?:[^"\\]|\\.)*")\s*$' % name, source, re.M)
        assert m, name
        out[name] = ast.literal_eval(m.group(1))  # C and Python agree on \" and \n
    for name in ("LINE_BYTES", "WATCHDOG_MS"):
        out[name] = int(re.search(r"^#define %s (\d+)\s*$" % name, source, re.M).group(1))
    return out


class FakeArduinoTest(RobotTestCase):
    def start(self, *args):
        log = self.tmp("arduino.log")
        p = subprocess.Popen([sys.executable, FAKE_ARDUINO, "--log", log, "--boot-ms", "50",
                              *args], stdout=subprocess.PIPE, bufsize=0)
        self.addCleanup(self.finish, p)
        path = p.stdout.readline().decode().strip()
        self.assertTrue(path.startswith("/dev/"), path)
        return p, path, log

    def open_port(self, path):
        fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(fd)
        closed = []
        self.addCleanup(lambda: closed or os.close(fd))

        def write(data):
            while data:
                data = data[os.write(fd, data):]
        link = Link(fd, write)
        link.close = lambda: closed.append(os.close(fd))
        return link

    def test_speaks_like_the_sketch(self):
        c = sketch_constants()
        self.assertEqual((c["LINE_BYTES"], c["WATCHDOG_MS"]), (96, 500))
        self.assertEqual(json.loads(c["HELLO_JSON"])["watchdog_ms"], c["WATCHDOG_MS"])
        sense = re.compile(re.escape(c["SENSE_PREFIX"].encode()) + rb"(\d+)"
                           + re.escape(c["SENSE_SUFFIX"].encode()) + rb"\Z")
        p, path, log = self.start()
        link = self.open_port(path)
        hello_line = link.readline()
        self.assertEqual(hello_line, c["HELLO_JSON"].encode() + b"\n")   # byte for byte
        hello = json.loads(hello_line)
        self.check_hello(hello)
        self.assertEqual(hello["name"], "arduino")
        self.assertEqual(hello["sensors"], [{"name": "light", "min": 0, "max": 1023}])

        def light(line):
            m = sense.match(line or b"")
            self.assertTrue(m, line)
            self.check_sense(json.loads(line), hello)
            return int(m.group(1))

        lights = [light(link.readline())]
        for act in ([1, 1], [0.5, 0.8], [1, 1]):
            link.send({"act": act})
            lights.append(light(link.readline()))
            self.assertTrue(link.quiet_for(0.01))
        self.assertTrue(lights[0] < lights[1] < lights[2] < lights[3], lights)  # forward: brighter
        link.write(b'{"act":[-1,1]}\r\n')
        self.assertLess(light(link.readline()), lights[3])

        def padded(n):
            line = b'{"act":[1,1]}'
            return line[:-1] + b" " * (n - len(line)) + b"}\n"
        self.assertEqual(len(padded(c["LINE_BYTES"])), c["LINE_BYTES"] + 1)
        link.write(padded(c["LINE_BYTES"]))          # fits the sketch's buffer: answered
        light(link.readline())
        link.write(padded(c["LINE_BYTES"] + 1))      # one byte too long: dropped
        self.assertTrue(link.quiet_for(0.2))
        link.write(b"garbage\n{\"act\":[1]}\n")      # not understood: ignored
        self.assertTrue(link.quiet_for(0.2))
        link.write(b'{"act": [0.5 , 0.5]}\n')        # the next line is fine again
        light(link.readline())
        link.send({"stop": True})
        self.assertTrue(link.quiet_for(0.1))
        events = self.read_log(log)
        self.assertEqual(events[0], {"event": "hello"})
        self.assertEqual(events[1], {"event": "act", "motors": [1, 1]})
        self.assertEqual(events[-1], {"event": "stop", "motors": [0, 0], "why": "fido"})
        self.assertEqual(len([e for e in events if e["event"] == "act"]), 6)

        link.send({"act": [0.3, 0.3]})
        light(link.readline())
        t = time.monotonic()
        time.sleep(0.3)
        events = self.read_log(log)
        if time.monotonic() - t < 0.45:          # (unless this machine is too busy to tell)
            self.assertEqual(events[-1]["event"], "act")
        self.assertTrue(self.wait_for(
            lambda: self.read_log(log)[-1].get("why") == "watchdog", 0.5))
        link.close()
        self.assertEqual(p.wait(timeout=3), 0)
        self.assertEqual(self.read_log(log)[-1].get("why"), "eof")

    def test_the_fakes_constants_are_the_sketchs(self):
        sys.path.insert(0, ROBOTS)
        self.addCleanup(sys.path.remove, ROBOTS)
        sys.dont_write_bytecode = True           # no __pycache__ in examples/
        import fake_arduino
        c = sketch_constants()
        for name, value in c.items():
            self.assertEqual(getattr(fake_arduino, name), value, name)

    def test_reopen_resets_with_stay(self):
        p, path, log = self.start("--stay")
        hello = None
        for _ in range(2):
            link = self.open_port(path)
            line = link.readline()
            hello = hello or line
            self.assertEqual(line, hello)
            self.assertTrue(link.readline().startswith(b'{"sense":['))
            link.send({"act": [1, 1]})
            self.assertTrue(link.readline().startswith(b'{"sense":['))
            link.close()
            self.assertTrue(self.wait_for(lambda: self.read_log(log)[-1].get("why") == "eof"))
        self.assertIsNone(p.poll())

    def test_idle_exit(self):
        p, path, log = self.start("--idle-exit", "0.3")
        self.assertEqual(p.wait(timeout=3), 0)


# ---------------------------------------------------------------------------------------------
class BadRobotTest(RobotTestCase):
    def start(self, mode, *args):
        p, link, err = self.spawn(BAD_ROBOT, "--mode", mode, *args)
        return p, link

    def good_start(self, link):
        hello = link.recv()
        self.check_hello(hello)
        self.assertEqual([s["name"] for s in hello["sensors"]], ["a", "b"])
        self.assertEqual((hello["sensors"][0]["min"], hello["sensors"][0]["max"]), (-1, 1))
        self.assertEqual((hello["sensors"][1]["min"], hello["sensors"][1]["max"]), (0, 1))
        self.assertEqual(len(hello["actuators"]), 2)
        self.check_sense(link.recv(), hello)
        return hello

    def misbehaves_at_act_2(self, mode, *args):
        """Act 1 is answered well; returns (process, link, hello) just after sending act 2."""
        p, link = self.start(mode, *args)
        hello = self.good_start(link)
        link.send({"act": [0.5, 0.5]})
        self.check_sense(link.recv(), hello)
        self.assertTrue(link.quiet_for(0.01))
        link.send({"act": [0.5, 0.5]})
        return p, link, hello

    def test_good_and_log(self):
        log = self.tmp("bad.log")
        p, link = self.start("good", "--log", log)
        hello = self.good_start(link)
        for _ in range(5):
            link.send({"act": [1, -1]})
            self.check_sense(link.recv(), hello)
            self.assertTrue(link.quiet_for(0.01))
        link.send({"stop": True})
        self.assertTrue(link.quiet_for(0.1))
        p.stdin.close()
        self.assertEqual(p.wait(timeout=3), 0)
        self.assertEqual([e["event"] for e in self.read_log(log)],
                         ["hello"] + ["act"] * 5 + ["stop", "close"])
        self.assertEqual(self.read_log(log)[1], {"event": "act", "values": [1, -1]})

    def test_garbage(self):
        _, link, _ = self.misbehaves_at_act_2("garbage")
        line = link.readline()
        self.assertTrue(line)
        with self.assertRaises(ValueError):
            json.loads(line)

    def test_wrong_count(self):
        _, link, _ = self.misbehaves_at_act_2("wrong-count")
        self.assertEqual(len(link.recv()["sense"]), 3)

    def test_nan(self):
        _, link, _ = self.misbehaves_at_act_2("nan")
        line = link.readline()
        self.assertIn(b"NaN", line)
        self.assertTrue(math.isnan(json.loads(line)["sense"][0]))

    def test_range(self):
        _, link, _ = self.misbehaves_at_act_2("range")
        self.assertEqual(link.recv()["sense"][0], 5.0)

    def test_huge(self):
        _, link, _ = self.misbehaves_at_act_2("huge")
        line = link.readline(10)
        self.assertEqual(len(line), 10 * 1024 * 1024 + 1)
        self.assertEqual(line.count(b"\n"), 1)

    def test_flood(self):
        _, link, hello = self.misbehaves_at_act_2("flood")
        for _ in range(50):
            self.check_sense(link.recv(), hello)
        self.assertTrue(link.quiet_for(0.05))

    def test_silent(self):
        p, link, _ = self.misbehaves_at_act_2("silent")
        self.assertTrue(link.quiet_for(0.4))
        self.assertIsNone(p.poll())

    def test_slow(self):
        _, link, hello = self.misbehaves_at_act_2("slow", "--delay-ms", "300")
        t = time.monotonic()
        self.check_sense(link.recv(), hello)
        self.assertGreaterEqual(time.monotonic() - t, 0.25)

    def test_exit(self):
        p, link, _ = self.misbehaves_at_act_2("exit", "--after", "2")
        self.assertEqual(p.wait(timeout=3), 3)
        self.assertEqual(link.readline(1), b"")

    def test_after(self):
        p, link = self.start("range", "--after", "4")
        hello = self.good_start(link)
        for _ in range(3):
            link.send({"act": [0, 0]})
            self.check_sense(link.recv(), hello)
        link.send({"act": [0, 0]})
        self.assertEqual(link.recv()["sense"][0], 5.0)

    def test_bad_hello(self):
        _, link = self.start("bad-hello")
        self.assertEqual(link.recv()["fido"], 2)

    def test_no_hello(self):
        _, link = self.start("no-hello")
        first = link.recv()
        self.assertIn("sense", first)
        self.assertNotIn("fido", first)

    def test_reward(self):
        _, link = self.start("reward")
        hello = self.good_start(link)
        for _ in range(3):
            link.send({"act": [0.1, 0.1]})
            msg = link.recv()
            self.check_sense(msg, hello)
            self.assertEqual(msg["reward"], 0.5)

    def test_tcp_reconnect_and_idle_exit(self):
        log = self.tmp("bad.log")
        p = subprocess.Popen([sys.executable, BAD_ROBOT, "--tcp-listen", "0", "--idle-exit", "0.5",
                              "--log", log], stdout=subprocess.PIPE, bufsize=0)
        self.addCleanup(self.finish, p)
        first = p.stdout.readline()
        self.assertRegex(first, rb"^PORT \d+\n$")
        port = int(first.split()[1])
        for _ in range(2):
            with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
                link = Link(s.fileno(), s.sendall)
                hello = self.good_start(link)
                link.send({"act": [1, 1]})
                self.check_sense(link.recv(), hello)
                link.send({"stop": True})
                self.assertTrue(link.quiet_for(0.05))
            self.assertTrue(self.wait_for(lambda: self.read_log(log)[-1]["event"] == "close"))
        self.assertEqual(p.wait(timeout=3), 0)   # no connection for 0.5 s: it exits
        self.assertEqual([e["event"] for e in self.read_log(log)],
                         ["hello", "act", "stop", "close"] * 2)

    def test_pty_reconnect(self):
        log = self.tmp("bad.log")
        p = subprocess.Popen([sys.executable, BAD_ROBOT, "--pty", "--mode", "wrong-count",
                              "--idle-exit", "3", "--log", log], stdout=subprocess.PIPE, bufsize=0)
        self.addCleanup(self.finish, p)
        first = p.stdout.readline()
        self.assertRegex(first, rb"^PTY /dev/\S+\n$")
        path = first.split()[1].decode()
        for _ in range(2):
            fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
            try:
                tty.setraw(fd)
                link = Link(fd, lambda data: os.write(fd, data))
                hello = self.good_start(link)
                link.send({"act": [1, 1]})
                self.check_sense(link.recv(), hello)
                link.send({"act": [1, 1]})
                self.assertEqual(len(link.recv()["sense"]), 3)
            finally:
                os.close(fd)
            # Fido waits 0.5 s before it reconnects; a reopen before the robot has seen the
            # close would look to it like the same connection going on.
            self.assertTrue(self.wait_for(lambda: self.read_log(log)[-1]["event"] == "close"))
        self.assertIsNone(p.poll())
        self.assertEqual([e["event"] for e in self.read_log(log)],
                         ["hello", "act", "act", "close"] * 2)


if __name__ == "__main__":
    unittest.main()
