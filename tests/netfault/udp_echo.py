#!/usr/bin/env python3
"""The path's own cost, measured (no ping on this machine):
`udp_echo.py serve ADDR` echoes UDP datagrams on ADDR:9750;
`udp_echo.py probe ADDR [COUNT]` sends COUNT (100) probes at 100 Hz and
prints one JSON line: sent, answered, RTT min/p50/max in ms."""
import json
import socket
import sys
import time

PORT = 9750


def serve(address):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind((address, PORT))
        while True:
            data, peer = s.recvfrom(256)
            s.sendto(data, peer)


def probe(address, count=100):
    rtts = []
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(0.35)  # > the 200 ms round trip of the 100 ms scenario
        for i in range(count):
            sent = time.monotonic()
            s.sendto(i.to_bytes(4, "big"), (address, PORT))
            try:
                while True:
                    data, _ = s.recvfrom(256)
                    if int.from_bytes(data, "big") == i:
                        rtts.append((time.monotonic() - sent) * 1000.0)
                        break
            except socket.timeout:
                pass
            time.sleep(max(0.0, sent + 0.01 - time.monotonic()))
    rtts.sort()
    result = {"sent": count, "answered": len(rtts)}
    if rtts:
        result.update(rtt_min_ms=round(rtts[0], 3), rtt_p50_ms=round(rtts[len(rtts) // 2], 3),
                      rtt_max_ms=round(rtts[-1], 3))
    print(json.dumps(result))


if __name__ == "__main__":
    if sys.argv[1] == "serve":
        serve(sys.argv[2])
    else:
        probe(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 100)
