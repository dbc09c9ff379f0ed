#!/usr/bin/env python3
"""Writes the binary stream fixtures and expected.json from the documented frame layout.

Layout (little-endian): u8 kind (1 changes, 2 snapshot chunk), u32 seq, u32 count, then per
voxel u16 key_x, u16 key_y, u16 key_z, u8 state (0 unknown, 1 free, 2 occupied).
The client's decoder (web/src/stream_decoder.js) and the server's encoder are both tested
against these files. Run from this directory: python3 make_fixtures.py
"""
import json
import struct


def frame(kind, seq, voxels, count=None):
    n = len(voxels) if count is None else count
    out = struct.pack('<BII', kind, seq, n)
    for x, y, z, s in voxels:
        out += struct.pack('<HHHB', x, y, z, s)
    return out


valid = [
    ('changes_small.bin', 1, 7,
     [(32768, 32768, 32768, 2), (32769, 32767, 32790, 1), (0, 65535, 1, 0)]),
    ('snapshot_empty.bin', 2, 0, []),
    ('changes_byte_order.bin', 1, 0xFFFFFFFF,
     [(0x1234, 0xABCD, 0x00FF, 1), (0x8000, 0x7FFF, 0xFF00, 2)]),
    ('snapshot_chunk.bin', 2, 0x01020304,
     [(32760 + i, 32770 - i, 32768 + (i % 3), i % 3) for i in range(16)]),
]
invalid = [
    ('invalid_short_header.bin', struct.pack('<BI', 1, 5), 'short_header'),
    ('invalid_length_mismatch.bin', frame(1, 3, [(1, 2, 3, 1)], count=2), 'length_mismatch'),
    ('invalid_trailing_bytes.bin', frame(1, 3, [(1, 2, 3, 1)]) + b'\x00', 'length_mismatch'),
    ('invalid_unknown_kind.bin', frame(9, 1, [(1, 2, 3, 1)]), 'unknown_kind'),
    ('invalid_unknown_state.bin', frame(1, 1, [(1, 2, 3, 3)]), 'unknown_state'),
    ('invalid_state_255.bin', frame(2, 1, [(1, 2, 3, 1), (4, 5, 6, 255)]), 'unknown_state'),
]

expected = {'valid': [], 'invalid': []}
for name, kind, seq, voxels in valid:
    data = frame(kind, seq, voxels)
    open(name, 'wb').write(data)
    expected['valid'].append({'file': name, 'bytes': len(data), 'kind': kind, 'seq': seq,
                              'voxels': [list(v) for v in voxels]})
for name, data, reason in invalid:
    open(name, 'wb').write(data)
    expected['invalid'].append({'file': name, 'bytes': len(data), 'reason': reason})
with open('expected.json', 'w') as f:
    json.dump(expected, f, indent=1)
    f.write('\n')
