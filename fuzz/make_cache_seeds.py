#!/usr/bin/python3
"""Writes tiny PC2 and MDD seeds (4 vertices, 3 frames) into the folder given."""
import struct, sys
out = sys.argv[1]
frames = [[(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]] * 3
with open(f"{out}/seed.pc2", "wb") as f:
    f.write(b"POINTCACHE2\0" + struct.pack("<iiffi", 1, 4, 0.0, 1.0, 3))
    for fr in frames:
        for v in fr:
            f.write(struct.pack("<3f", *v))
with open(f"{out}/seed.mdd", "wb") as f:
    f.write(struct.pack(">ii", 3, 4) + struct.pack(">3f", 0.0, 1 / 30, 2 / 30))
    for fr in frames:
        for v in fr:
            f.write(struct.pack(">3f", *v))
