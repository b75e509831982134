#!/usr/bin/env python3
"""Writes a binary FBX 7.x file as ASCII FBX text (fuzz seeds only).

    scripts/fbx_binary_to_ascii.py IN.fbx OUT.fbx [MAX_ARRAY [compact]]

Arrays are cut to MAX_ARRAY values (default 16; KeyAttrDataFloat to four
times that), so that a real take becomes a small seed with the real
structure: curve times and values stay the same length. With "compact",
Properties70 entries the reader does not use are left out as well. Used by
scripts/fuzz.sh for fuzz_fbx_ascii; the output is never kept in the project.
"""
import struct
import sys
import zlib


def main():
    data = open(sys.argv[1], 'rb').read()
    limit = int(sys.argv[3]) if len(sys.argv) > 3 else 16
    compact = len(sys.argv) > 4 and sys.argv[4] == 'compact'
    used = {'Lcl Translation', 'Lcl Rotation', 'Lcl Scaling', 'PreRotation', 'PostRotation', 'RotationOffset',
            'RotationPivot', 'ScalingOffset', 'ScalingPivot', 'RotationOrder', 'InheritType', 'TimeMode',
            'CustomFrameRate', 'UnitScaleFactor', 'UpAxis', 'UpAxisSign', 'FrontAxis', 'FrontAxisSign', 'CoordAxis',
            'CoordAxisSign', 'LocalStart', 'LocalStop', 'd|X', 'd|Y', 'd|Z', 'Weight', 'BlendMode', 'Mute'}
    if not data.startswith(b'Kaydara FBX Binary  \0'):
        sys.exit('not a binary FBX file')
    version = struct.unpack_from('<I', data, 23)[0]
    wide = version >= 7500
    header = 25 if wide else 13
    out = ['; FBX %d.%d.0 project file (converted from binary)\n' % (version // 1000, version % 1000 // 100)]

    def scalar(t, pos):
        fmt = {'Y': '<h', 'C': '<b', 'I': '<i', 'L': '<q', 'F': '<f', 'D': '<d'}[t]
        return struct.unpack_from(fmt, data, pos)[0], pos + struct.calcsize(fmt)

    def record(pos, depth, name_hint):
        fields = '<QQQ' if wide else '<III'
        end, count, _ = struct.unpack_from(fields, data, pos)
        if end == 0:
            return None
        name_len = data[pos + header - 1]
        name = data[pos + header:pos + header + name_len].decode('latin-1')
        p = pos + header + name_len
        props = []
        arrays = []
        for _ in range(count):
            t = chr(data[p]); p += 1
            if t in 'YCILFD':
                v, p = scalar(t, p)
                props.append(repr(float(v)) if t in 'FD' else str(v))
            elif t in 'SR':
                n = struct.unpack_from('<I', data, p)[0]
                raw = data[p + 4:p + 4 + n]; p += 4 + n
                if b'\x00\x01' in raw:  # "Name\0\1Class" -> "Class::Name"
                    a, b = raw.split(b'\x00\x01', 1)
                    raw = b + b'::' + a
                text = raw.decode('latin-1').replace('"', "'")
                props.append('"%s"' % ''.join(c if ' ' <= c <= '~' else '?' for c in text))
            else:
                n, enc, stored = struct.unpack_from('<III', data, p)
                raw = data[p + 12:p + 12 + stored]; p += 12 + stored
                if enc:
                    raw = zlib.decompress(raw)
                fmt = {'f': 'f', 'd': 'd', 'i': 'i', 'l': 'q', 'b': 'B', 'c': 'B'}.get(t)
                if fmt is None:
                    continue
                values = list(struct.unpack('<%d%s' % (n, fmt), raw))
                keep = limit * 4 if name == 'KeyAttrDataFloat' else limit
                if name == 'KeyAttrDataFloat' and t == 'f':
                    # ASCII files write the packed weights as their integer bits.
                    values = [v if i % 4 != 2 else struct.unpack('<I', struct.pack('<f', v))[0] for i, v in enumerate(values)]
                arrays.append(values[:keep])
        if compact and name == 'P' and props and props[0].strip('"') not in used:
            return '', end
        indent = '\t' * depth
        line = indent + name + ': ' + ', '.join(props)
        children = []
        while p < end - header:
            child = record(p, depth + 1, name)
            children.append(child[0])
            p = child[1]
        if arrays:
            values = arrays[0]
            text = ','.join(repr(v) if isinstance(v, float) else str(v) for v in values)
            out_lines = [indent + name + ': *%d {\n' % len(values), indent + '\ta: ' + text + '\n', indent + '}\n']
            return ''.join(out_lines), end
        if children or end > p:
            return line + ' {\n' + ''.join(children) + indent + '}\n', end
        return line + '\n', end

    pos = 27
    while True:
        result = record(pos, 0, '')
        if result is None:
            break
        out.append(result[0])
        pos = result[1]
    open(sys.argv[2], 'w').write(''.join(out))


if __name__ == '__main__':
    main()
