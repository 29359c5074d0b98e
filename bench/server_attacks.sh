#!/usr/bin/env bash
# Replays the hostile requests of docs/SECURITY.md against a `camruler serve` on loopback and
# prints, per attack: the answer's status, the time to it, the server's RSS (now and peak) and
# whether /api/health still answers. Everything is bounded: each attack stops by itself (at most
# ~25 s for the slow clients), the server is stopped at the end.
#
#   bench/server_attacks.sh [path/to/camruler]     (default: build/camruler)
set -euo pipefail
camruler=${1:-build/camruler}
[[ -x $camruler ]] || { echo "no camruler binary at $camruler (build it, or pass its path)" >&2; exit 2; }
work=$(mktemp -d)
trap 'kill $server 2>/dev/null || true; wait $server 2>/dev/null || true; rm -rf "$work"' EXIT

"$camruler" serve --host 127.0.0.1 --port 0 >"$work/out" 2>"$work/log" &
server=$!
for _ in $(seq 100); do
  grep -q 'http://' "$work/out" 2>/dev/null && break
  sleep 0.1
done
port=$(grep -o 'http://127.0.0.1:[0-9]*' "$work/out" | head -1 | sed 's/.*://')
[[ -n $port ]] || { echo "the server did not start:" >&2; cat "$work/log" >&2; exit 1; }

python3 - "$port" "$server" "$work/log" <<'PY'
import socket, sys, threading, time, zlib

port, pid, log_path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
host = f"127.0.0.1:{port}"

def rss_mb():
    now = peak = 0.0
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"): now = int(line.split()[1]) / 1024
            if line.startswith("VmHWM:"): peak = int(line.split()[1]) / 1024
    return now, peak

def connect(timeout=30):
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    return s

def status_of(data):
    parts = data.split(b" ", 2)
    return int(parts[1]) if len(parts) > 1 and parts[0].startswith(b"HTTP/") and parts[1].isdigit() else None

def health():
    """Status and seconds of one GET /api/health (None when it did not answer within 5 s)."""
    start = time.monotonic()
    try:
        s = connect(timeout=5)
        s.sendall(f"GET /api/health HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n".encode())
        data = s.recv(64)
        s.close()
        return status_of(data), time.monotonic() - start
    except OSError:
        return None, time.monotonic() - start

def send_until_answer(head, body_pieces, limit_s=20):
    """Sends head, then pieces, while watching for the answer. Returns (status, seconds)."""
    s = connect()
    start = time.monotonic()
    answer = bytearray()
    done = threading.Event()
    def reader():
        try:
            while not done.is_set():
                chunk = s.recv(65536)
                if not chunk: break
                answer.extend(chunk)
                if b"\r\n" in answer: break
        except OSError:
            pass
        done.set()
    t = threading.Thread(target=reader); t.start()
    try:
        s.sendall(head)
        for piece in body_pieces:
            if done.is_set() or time.monotonic() - start > limit_s: break
            s.sendall(piece)
    except OSError:
        pass  # the server closed on us: its answer, if any, has been read
    done.wait(max(0.1, limit_s - (time.monotonic() - start)))
    elapsed = time.monotonic() - start
    done.set()
    try: s.shutdown(socket.SHUT_RDWR)
    except OSError: pass
    s.close(); t.join()
    return status_of(bytes(answer)), elapsed

start_rss = rss_mb()[0]
rows = []
def row(name, status, seconds, expected):
    now, peak = rss_mb()
    h, _ = health()
    ok = status == expected and seconds < 1.0 and peak < 200 and h == 200
    rows.append((name, status, seconds, now, peak, h, "ok" if ok else "FAIL"))

upload = f"POST /api/measure HTTP/1.1\r\nHost: {host}\r\nContent-Type: image/jpeg\r\n"
mb = b"\0" * (1 << 20)

# 1. 200 MB chunked body.
chunk = b"100000\r\n" + mb + b"\r\n"
status, t = send_until_answer((upload + "Transfer-Encoding: chunked\r\n\r\n").encode(), (chunk for _ in range(200)))
row("chunked body, 200 MB", status, t, 411)

# 2. gzip bomb: ~1 MB that inflates to 1 GB.
z = zlib.compressobj(9, zlib.DEFLATED, 31)
bomb = b"".join(z.compress(mb) for _ in range(1024)) + z.flush()
status, t = send_until_answer((upload + f"Content-Encoding: gzip\r\nContent-Length: {len(bomb)}\r\n\r\n").encode(), [bomb])
row(f"gzip body, {len(bomb) / 1e6:.1f} MB -> 1 GB", status, t, 415)

# 3. A request line without a newline that goes on and on (up to 100 MB).
status, t = send_until_answer(b"GET /", (b"a" * 65536 for _ in range(1600)))
row("request line without newline", status, t, 414)

# 4. Headers that never end.
status, t = send_until_answer(f"GET / HTTP/1.1\r\nHost: {host}\r\n".encode(), (b"X-A: " + b"b" * 1000 + b"\r\n" for _ in range(100000)))
row("headers without end", status, t, 431)

# 5. POST without Content-Length.
status, t = send_until_answer((upload + "\r\n").encode(), [b"\xff\xd8\xff" * 1000])
row("POST without Content-Length", status, t, 411)

# 6. A foreign web page posting a photo.
status, t = send_until_answer((upload + "Origin: http://example.com\r\nContent-Length: 4\r\n\r\n").encode(), [b"\xff\xd8\xff\xe0"])
row("foreign Origin (http://example.com)", status, t, 403)

# 7. DNS rebinding: a foreign name for this address.
status, t = send_until_answer(f"GET /api/health HTTP/1.1\r\nHost: attacker.example:{port}\r\n\r\n".encode(), [])
row("foreign Host (DNS rebinding)", status, t, 403)

# 8. 2700 ranges of /app.js.
ranges = "bytes=0-" + ",0-" * 2700
status, t = send_until_answer(f"GET /app.js HTTP/1.1\r\nHost: {host}\r\nRange: {ranges}\r\n\r\n".encode(), [])
row("Range with 2700 parts on /app.js", status, t, 416)

# 9. An escape sequence in the path: answered, and written escaped to the log.
status, t = send_until_answer(f"GET /%1b]0;x%07%0a HTTP/1.1\r\nHost: {host}\r\n\r\n".encode(), [])
row("ESC ] 0 ; x BEL LF in the path", status, t, 404)
time.sleep(0.2)
raw_log = open(log_path, "rb").read()
escaped = b"\\x1b]0;x\\x07\\x0a" in raw_log and b"\x1b" not in raw_log and b"\x07" not in raw_log

# 10. 14 connections sending one byte every 8 s; /api/health polled meanwhile.
slow_request = f"GET /api/health HTTP/1.1\r\nHost: {host}\r\n\r\n".encode()
slow = [connect() for _ in range(14)]
slow_answers = [None] * 14
start = time.monotonic()
def trickle(i, s):
    try:
        for b in slow_request:
            if time.monotonic() - start > 24: return  # bounded, whatever the server does
            s.sendall(bytes([b]))
            s.settimeout(8)
            try:
                data = s.recv(64)
                if data: slow_answers[i] = (status_of(data), time.monotonic() - start); return
                return
            except socket.timeout:
                pass
    except OSError:
        pass
threads = [threading.Thread(target=trickle, args=(i, s)) for i, s in enumerate(slow)]
for th in threads: th.start()
checks = []
while time.monotonic() - start < 20:
    checks.append(health()); time.sleep(0.5)
for th in threads: th.join()
for s in slow: s.close()
answered = [c for c in checks if c[0] == 200]
worst = max(c[1] for c in checks)
now, peak = rss_mb()
slow_status = sorted({a[0] for a in slow_answers if a})
slow_time = max((a[1] for a in slow_answers if a), default=float("nan"))

print(f"camruler serve on {host} (RSS {start_rss:.1f} MB at start): per attack, the status, the time to it, the server's RSS after it")
print("(now / peak since start) and /api/health right after; 'ok' = expected status, < 1 s, peak < 200 MB, health 200\n")
print(f"{'attack':40} {'status':>6} {'time s':>7} {'RSS MB':>7} {'peak MB':>8} {'health':>6}")
for name, status, t, now_mb, peak_mb, h, verdict in rows:
    print(f"{name:40} {str(status):>6} {t:7.3f} {now_mb:7.1f} {peak_mb:8.1f} {str(h):>6}  {verdict}")
print(f"\nlog line of the escape sequence written escaped, no raw ESC/BEL in the log: {'ok' if escaped else 'FAIL'}")
print(f"14 slow clients (1 byte / 8 s) for 20 s: /api/health answered {len(answered)} of {len(checks)} checks, "
      f"slowest {worst:.3f} s; the slow clients got {slow_status} after {slow_time:.1f} s; RSS {now:.1f} MB, peak {peak:.1f} MB"
      f"  {'ok' if len(answered) == len(checks) and worst < 1 and peak < 200 else 'FAIL'}")
failed = sum(r[6] != "ok" for r in rows) + (not escaped) + (len(answered) != len(checks))
sys.exit(1 if failed else 0)
PY
