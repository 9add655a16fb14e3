#!/usr/bin/env python3
"""A robot for Fido's tests that breaks the robot protocol (docs/robot-protocol.md) on purpose.

    bad_robot.py --mode MODE [--after N] [--delay-ms MS] [--log FILE]
                 [--tcp-listen PORT [--hang-connects] | --pty] [--idle-exit SECONDS]

The `good` robot: sensors `a` in [-1, 1] and `b` in [0, 1], actuators `u` and `v` in [-1, 1]
(stop 0); each act moves a by 0.1 u and b by 0.05 v. The other modes behave like `good` until
act number N (--after, default 2, counted per connection) and then, on that act and every later
one, misbehave:
  garbage      answers with a line that is not JSON
  wrong-count  answers with a sense of 3 values
  nan          answers {"sense": [NaN, b]} (the bare token NaN, as json.dumps writes it)
  range        answers with a = 5.0 (declared [-1, 1])
  huge         answers with one 10 MiB line ending in its only newline (blocks when unread)
  flood        answers with 50 sense lines
  silent       never answers (but keeps reading and running)
  slow         answers after --delay-ms (default 2000)
  exit         exits with status 3 without answering
Modes that misbehave at once: bad-hello (a hello with "fido": 2), no-hello (a sense line before
the hello); reward is `good` with "reward": 0.5 in every answer to an act.
Transports: stdin/stdout (default; exits at EOF); --tcp-listen PORT listens on 127.0.0.1 (0 = a
free port), prints "PORT <n>" first and serves one connection at a time (with --hang-connects,
only the first: then it fills its listen queue and never accepts again, so that a new connect
hangs, its SYN unanswered, until --idle-exit); --pty opens a pty pair,
prints "PTY <path>" first and speaks on the master each time the slave is opened. Both serve new
connections until --idle-exit seconds (default 20) pass without one.
--log FILE appends a JSON line per event: {"event":"hello"}, {"event":"act","values":[u,v]},
{"event":"stop"} (on {"stop":true}) and {"event":"close"} (the link closed).
"""
import argparse, json, os, select, socket, sys, time, tty

MODES = ["good", "garbage", "wrong-count", "nan", "range", "huge", "flood", "silent", "slow",
         "exit", "bad-hello", "no-hello", "reward"]
HUGE_BYTES = 10 * 1024 * 1024


class Closed(Exception):
    pass


def log(a, **event):
    if a.log:
        with open(a.log, "a") as f:
            f.write(json.dumps(event) + "\n")


def session(a, read, write):
    """Speak on one connection until it closes. read() -> bytes (b"" at EOF); write(bytes)."""
    def send(obj):
        write((json.dumps(obj) + "\n").encode())

    state = [0.0, 0.5]
    sense = lambda: [round(state[0], 4), round(state[1], 4)]
    if a.mode == "no-hello":
        send({"sense": sense()})
    wheel = {"min": -1, "max": 1, "stop": 0}
    send({"fido": 2 if a.mode == "bad-hello" else 1, "name": "bad-robot",
          "sensors": [{"name": "a", "min": -1, "max": 1}, {"name": "b", "min": 0, "max": 1}],
          "actuators": [{"name": "u", **wheel}, {"name": "v", **wheel}]})
    log(a, event="hello")
    send({"sense": sense()})
    acts, buf = 0, b""
    while True:
        chunk = read()
        if not chunk:
            return
        *lines, buf = (buf + chunk).split(b"\n")
        for line in lines:
            try:
                msg = json.loads(line)
            except ValueError:
                print(f"bad_robot: not JSON: {line[:80]!r}", file=sys.stderr)
                continue
            if not isinstance(msg, dict):
                continue
            if msg.get("stop") is True:
                log(a, event="stop")
            if not isinstance(msg.get("act"), list):
                continue
            acts += 1
            u, v = (float(x) if type(x) in (int, float) else 0.0
                    for x in (msg["act"] + [0, 0])[:2])
            log(a, event="act", values=[u, v])
            state[0] = max(-1.0, min(1.0, state[0] + 0.1 * u))
            state[1] = max(0.0, min(1.0, state[1] + 0.05 * v))
            answer = {"sense": sense()}
            if a.mode == "reward":
                answer["reward"] = 0.5
            if acts < a.after or a.mode in ("good", "reward", "bad-hello", "no-hello"):
                send(answer)
            elif a.mode == "garbage":
                write(b"this is not JSON\n")
            elif a.mode == "wrong-count":
                send({"sense": sense() + [0.0]})
            elif a.mode == "nan":
                send({"sense": [float("nan"), sense()[1]]})
            elif a.mode == "range":
                send({"sense": [5.0, sense()[1]]})
            elif a.mode == "huge":
                head, tail = b'{"sense":[0,0],"pad":"', b'"}'
                write(head)
                pad = HUGE_BYTES - len(head) - len(tail)
                for start in range(0, pad, 65536):
                    write(b"x" * min(65536, pad - start))
                write(tail + b"\n")
            elif a.mode == "flood":
                write(((json.dumps(answer) + "\n") * 50).encode())
            elif a.mode == "slow":
                time.sleep(a.delay_ms / 1000)
                send(answer)
            elif a.mode == "exit":
                os._exit(3)
            # silent: no answer


def write_fd(fd):
    def write(data):
        try:
            while data:
                data = data[os.write(fd, data):]
        except OSError as e:                     # EPIPE, EIO: the other side has gone
            raise Closed() from e
    return write


def read_fd(fd):
    def read():
        try:
            return os.read(fd, 65536)
        except OSError:                          # a pty master reads EIO when the slave closes
            return b""
    return read


def serve_tcp(a):
    server = socket.create_server(("127.0.0.1", a.tcp_listen), backlog=1)
    server.settimeout(a.idle_exit)
    print(f"PORT {server.getsockname()[1]}", flush=True)
    while True:
        try:
            conn, _ = server.accept()
        except socket.timeout:
            return
        conn.settimeout(None)
        with conn:
            try:
                session(a, read_fd(conn.fileno()), write_fd(conn.fileno()))
            except Closed:
                pass
        log(a, event="close")
        if a.hang_connects:
            # Linux drops a SYN while the accept queue holds more than the backlog: with a backlog
            # of 0, one connection of our own that is never accepted makes every later one hang.
            server.listen(0)
            filler = socket.create_connection(server.getsockname())
            time.sleep(a.idle_exit)
            filler.close()
            return


def serve_pty(a):
    master, slave = os.openpty()
    tty.setraw(slave)
    print(f"PTY {os.ttyname(slave)}", flush=True)
    os.close(slave)                              # the master now sees POLLHUP until an open
    poll = select.poll()
    poll.register(master, select.POLLIN)
    idle_since = time.monotonic()
    while time.monotonic() - idle_since < a.idle_exit:
        if any(ev & select.POLLHUP for _, ev in poll.poll(20)):
            time.sleep(0.02)                     # nobody has the slave open
            continue
        time.sleep(0.1)                          # opened: let the opener set up the port
        try:
            session(a, read_fd(master), write_fd(master))
        except Closed:
            pass
        log(a, event="close")
        idle_since = time.monotonic()


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--mode", choices=MODES, default="good")
    p.add_argument("--after", type=int, default=2, help="the act that misbehaves (from 1)")
    p.add_argument("--delay-ms", type=int, default=2000, help="slow: the delay of each answer")
    p.add_argument("--log", metavar="FILE", help="append one JSON line per event to FILE")
    p.add_argument("--tcp-listen", type=int, metavar="PORT", help="serve on 127.0.0.1:PORT")
    p.add_argument("--hang-connects", action="store_true",
                   help="--tcp-listen: after the first connection, let every connect hang")
    p.add_argument("--pty", action="store_true", help="serve on a pty; print its path")
    p.add_argument("--idle-exit", type=float, default=20, metavar="SECONDS",
                   help="--tcp-listen/--pty: exit after this long without a connection")
    a = p.parse_args()
    if a.tcp_listen is not None:
        serve_tcp(a)
    elif a.pty:
        serve_pty(a)
    else:
        try:
            session(a, read_fd(0), write_fd(1))
        except Closed:
            pass
        log(a, event="close")


if __name__ == "__main__":
    main()
