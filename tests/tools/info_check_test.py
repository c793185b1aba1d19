#!/usr/bin/env python3
"""info_check_test.py BAKE INFO SRC WORK: `puppet-info --check` re-measures probes.

Bakes the default puppet, checks that `puppet-info --check` accepts the pack and that the summary
names each lookup table's nodal functions and sync mode, then shifts the
stored u* of the first LOOK table (recomputing the section and table CRC-32C, so only the
re-measurement can notice) and checks that --check now fails, exit 1, naming the table.
Layout: schemas/pack.md (header, section table, LOOK entry)."""
import os, struct, subprocess, sys

def crc32c(data, crc=0xFFFFFFFF):
    table = crc32c.table
    for b in data:
        crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8)
    return crc ^ 0xFFFFFFFF
crc32c.table = []
for i in range(256):
    c = i
    for _ in range(8):
        c = (c >> 1) ^ 0x82F63B78 if c & 1 else c >> 1
    crc32c.table.append(c)

def main():
    bake, info, src, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    manifest = os.path.join(src, "content/puppet/puppet.bake.yaml")
    pack = os.path.join(work, "puppet.pack")
    r = subprocess.run([bake, manifest, "-o", pack, "-q"], capture_output=True, text=True)
    if r.returncode != 0:
        print("FAIL bake:", r.stderr); return 1
    fails = 0
    r = subprocess.run([info, "--check", pack], capture_output=True, text=True)
    if r.returncode == 0: print("ok   --check accepts the baked pack")
    else: print("FAIL --check on a good pack:", r.returncode, r.stderr); fails += 1

    # --source: every clip against the glTF it was baked from (faithful clips, issue 15)
    glb = os.path.abspath(os.path.join(src, "content/puppet/puppet.glb"))
    r = subprocess.run([info, "--check", "--source", glb, pack], capture_output=True, text=True)
    if r.returncode == 0 and "max model-space error against" in r.stdout and "clip walk" in r.stdout:
        print("ok   --check --source: " + r.stdout.strip().splitlines()[-2].strip())
    else: print("FAIL --check --source on the baked pack:", r.returncode, r.stdout[-600:], r.stderr); fails += 1
    # the same puppet resampled at a fixed 8 Hz: the frames no longer follow the source
    coarse = os.path.join(work, "coarse.bake.yaml")
    text = open(manifest).read().replace("source: puppet.glb", "source: " + glb).replace("frame_rate: 30", "frame_rate: 8")
    open(coarse, "w").write(text)
    cpack = os.path.join(work, "coarse.pack")
    r = subprocess.run([bake, coarse, "-o", cpack, "-q", "--allow", "all"], capture_output=True, text=True)
    if r.returncode != 0:
        r = subprocess.run([bake, coarse, "-o", cpack, "-q"], capture_output=True, text=True)
    if r.returncode != 0:
        print("FAIL bake at 8 Hz:", r.stderr[-600:]); fails += 1
    else:
        r = subprocess.run([info, "--check", "--source", glb, cpack], capture_output=True, text=True)
        if r.returncode == 1 and "mm away from animation" in r.stderr:
            print("ok   --check --source rejects clips resampled at 8 Hz:", r.stderr.strip().splitlines()[-1])
        else: print("FAIL --check --source on an 8 Hz pack: rc", r.returncode, r.stderr); fails += 1
    r = subprocess.run([info, pack], capture_output=True, text=True)
    if r.returncode == 0 and "nodal linear, sync contacts" in r.stdout:
        print("ok   the summary names the table's nodal functions and sync mode")
    else: print("FAIL summary:", r.returncode, r.stdout[-400:]); fails += 1

    b = bytearray(open(pack, "rb").read())
    count, = struct.unpack_from("<I", b, 32)
    look = None
    for i in range(count):
        e = 64 + 32 * i
        typ, flags, off, size, crc = struct.unpack_from("<IIQQI", b, e)
        if typ.to_bytes(4, "little") == b"LOOK":
            look = (e, off, size)
    if look is None:
        print("FAIL no LOOK section in the baked pack"); return 1
    e, off, size = look
    version, = struct.unpack_from("<I", b, off)
    header = {1: 112, 2: 116, 3: 120, 4: 124}.get(version)
    if header is None:
        print("FAIL LOOK section version", version); return 1
    dim, = struct.unpack_from("<I", b, off + 16 + 8)
    probes, = struct.unpack_from("<I", b, off + 16 + 64)
    # probe_u (after probe_p), axis 0 (the measured speed axis): shift every probe by
    # 5 cm/s, a table that is consistent in itself but no longer what the clips do
    for k in range(probes):
        at = off + 16 + header + probes * dim * 4 + k * dim * 4
        u, = struct.unpack_from("<f", b, at)
        struct.pack_into("<f", b, at, u + 0.05)
    struct.pack_into("<I", b, e + 24, crc32c(bytes(b[off:off + size])))
    struct.pack_into("<I", b, 40, crc32c(bytes(b[64:64 + 32 * count])))
    bad = os.path.join(work, "tampered.pack")
    open(bad, "wb").write(b)
    r = subprocess.run([info, "--check", bad], capture_output=True, text=True)
    if r.returncode == 1 and "re-measured" in r.stderr:
        print("ok   --check rejects a tampered probe table:", r.stderr.strip().splitlines()[-1])
    else:
        print("FAIL --check on a tampered table: rc", r.returncode, r.stderr); fails += 1
    r = subprocess.run([info, bad], capture_output=True, text=True)
    if r.returncode == 0: print("ok   the tampered pack still loads (the loader checks bytes, --check checks content)")
    else: print("FAIL tampered pack does not load:", r.stderr); fails += 1
    print("%d passed, %d failed" % (6 - fails, fails))
    return 1 if fails else 0

sys.exit(main())
