#!/usr/bin/env python3
"""One line per RTPS submessage of application-defined endpoints in a pcap
(tshark's RTPS dissector, PDML output): time, source, submessage, writer and
reader entity ids, sequence numbers (DATA: writerSN; HEARTBEAT: first..last;
GAP: start, list base + bitmap; ACKNACK: base, numBits, missing).

  rtps-summary.py FILE.pcap [--writer ENTITYID_HEX] [--all]

--all keeps the builtin (discovery) endpoints too. Needs tshark (Debian: tshark).
"""
import subprocess
import sys
import xml.etree.ElementTree as ET


def main():
    args = sys.argv[1:]
    if not args or args[0].startswith("-"):
        sys.exit(__doc__)
    pcap, want_writer, keep_all = args[0], None, "--all" in args
    if "--writer" in args:
        want_writer = args[args.index("--writer") + 1].lower()
    proc = subprocess.run(["tshark", "-r", pcap, "-T", "pdml"], capture_output=True, text=True, check=True)
    root = ET.fromstring(proc.stdout)
    for pkt in root.iter("packet"):
        t = src = None
        subs = []
        for f in pkt.iter("field"):
            n, show, sname = f.get("name"), f.get("show"), f.get("showname") or ""
            if n == "frame.time_relative":
                t = float(show)
            elif n == "ip.src":
                src = show
            elif n == "rtps.sm.id":
                subs.append({"kind": sname.split(":")[1].split("(")[0].strip(), "seq": [], "bits": []})
            elif not subs:
                continue
            elif n == "rtps.sm.wrEntityId":
                subs[-1]["wr"] = show
            elif n == "rtps.sm.rdEntityId":
                subs[-1]["rd"] = show
            elif n == "rtps.sm.seqNumber" or n.endswith("bitmapBase") or n == "rtps.bitmap.num_bits":
                subs[-1]["seq"].append(sname)
            elif n == "rtps.flag.final" and show == "1":
                subs[-1]["final"] = True
        frame = pkt.find("proto[@name='frame']/field[@name='frame.number']")
        num = frame.get("show") if frame is not None else "?"
        for s in subs:
            wr = s.get("wr")
            if wr is None:
                continue
            kind_byte = int(wr, 16) & 0xFF
            builtin = kind_byte & 0xC0 == 0xC0
            if builtin and not keep_all:
                continue
            if want_writer and wr.lower() != want_writer:
                continue
            print(f"{num:>6} {t:10.6f} {src:>12} {s['kind']:<9} wr={wr} rd={s.get('rd')} "
                  f"{'F ' if s.get('final') else ''}{'; '.join(s['seq'])}")


if __name__ == "__main__":
    main()
