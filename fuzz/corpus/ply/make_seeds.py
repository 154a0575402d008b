#!/usr/bin/env python3
"""Writes the PLY seeds of fuzz_ply_reader into this folder (run it from anywhere; the .ply files are committed).

Each seed is small (well under the fuzzers' 8 KB -max_len) and exercises one part of host/shapes/ply_reader.h:
the three formats, every scalar type and spelling, lists to skip, face_indices, quads, CRLF headers, and the
shape of the pbrt-v4 PLY that made Assimp abort (x y z nx ny nz u v float, list uint8 int, triangles only).
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
CODES = {'char': 'b', 'int8': 'b', 'uchar': 'B', 'uint8': 'B', 'short': 'h', 'int16': 'h', 'ushort': 'H',
         'uint16': 'H', 'int': 'i', 'int32': 'i', 'uint': 'I', 'uint32': 'I', 'float': 'f', 'float32': 'f',
         'double': 'd', 'float64': 'd'}


def ply(fmt, elements, eol='\n', comments=()):
    """elements: [(name, [(type, name) or ('list', ctype, vtype, name)], rows)]; a list value is a Python list."""
    head = ['ply', 'format %s 1.0' % fmt] + ['comment ' + c for c in comments]
    for name, props, rows in elements:
        head.append('element %s %d' % (name, len(rows)))
        for p in props:
            head.append('property ' + ' '.join(p[:-1]) + ' ' + p[-1])
    head.append('end_header')
    out = (eol.join(head) + eol).encode()
    order = '>' if fmt == 'binary_big_endian' else '<'
    for name, props, rows in elements:
        for row in rows:
            words = []
            for p, v in zip(props, row):
                if p[0] == 'list':
                    if fmt == 'ascii':
                        words += [str(len(v))] + [repr(x) for x in v]
                    else:
                        out += struct.pack(order + CODES[p[1]], len(v))
                        out += b''.join(struct.pack(order + CODES[p[2]], x) for x in v)
                elif fmt == 'ascii':
                    words.append(repr(v))
                else:
                    out += struct.pack(order + CODES[p[0]], v)
            if fmt == 'ascii':
                out += (' '.join(words) + '\n').encode()
    return out


XYZ = [('float', 'x'), ('float', 'y'), ('float', 'z')]
SQUARE = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)]


def seeds():
    yield 'ascii-triangle.ply', ply('ascii', [('vertex', XYZ, SQUARE[:3]),
                                              ('face', [('list', 'uchar', 'int', 'vertex_indices')], [([0, 1, 2],)])])
    # The Assimp-abort shape, a 4 x 3 grid of triangles.
    props = XYZ + [('float', 'nx'), ('float', 'ny'), ('float', 'nz'), ('float', 'u'), ('float', 'v')]
    verts = [(i / 4, j / 3, 0.1 * math.sin(i + j), 0.0, 0.0, 1.0, i / 4, j / 3) for j in range(4) for i in range(5)]
    faces = []
    for j in range(3):
        for i in range(4):
            a = j * 5 + i
            faces += [([a, a + 1, a + 6],), ([a, a + 6, a + 5],)]
    yield 'binle-assimp-abort-shape.ply', ply('binary_little_endian', [
        ('vertex', props, verts), ('face', [('list', 'uint8', 'int', 'vertex_indices')], faces)])
    # Quads, normals, s t, comments and obj_info, CRLF header.
    props = XYZ + [('float', 'nx'), ('float', 'ny'), ('float', 'nz'), ('float', 's'), ('float', 't')]
    verts = [p + (0.0, 0.0, 1.0, p[0], p[1]) for p in SQUARE] + [(2.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 0.0)]
    data = ply('ascii', [('vertex', props, verts),
                         ('face', [('list', 'uchar', 'int', 'vertex_indices')], [([0, 1, 2, 3],), ([1, 4, 2],)])],
               eol='\r\n', comments=['quads and normals'])
    yield 'ascii-crlf-quads-normals-st.ply', data.replace(b'end_header', b'obj_info seed\r\nend_header')
    # Big endian: double positions, ushort counts, uint indices, face_indices.
    props = [('double', 'x'), ('double', 'y'), ('double', 'z')]
    yield 'binbe-double-ushort-faceindices.ply', ply('binary_big_endian', [
        ('vertex', props, SQUARE),
        ('face', [('list', 'ushort', 'uint', 'vertex_indices'), ('int', 'face_indices')],
         [([0, 1, 2], 7), ([0, 2, 3], -1)])])
    # Extra elements and properties to skip, lists among them; texture_u texture_v; char counts.
    props = [('double', 'confidence'), ('list', 'uchar', 'float', 'junk')] + XYZ + \
        [('float', 'texture_u'), ('float', 'texture_v'), ('uchar', 'red')]
    verts = [(0.5, [1.5] * i) + p + (p[0], p[1], 200) for i, p in enumerate(SQUARE)]
    yield 'binle-skipped-elements.ply', ply('binary_little_endian', [
        ('edge', [('int', 'vertex1'), ('int', 'vertex2'), ('list', 'uint', 'double', 'w')],
         [(0, 1, []), (1, 2, [0.5, 0.25])]),
        ('vertex', props, verts),
        ('face', [('uchar', 'flags'), ('list', 'char', 'short', 'vertex_indices'), ('list', 'uchar', 'float', 'tc')],
         [(1, [0, 1, 2], [0.0, 1.0]), (2, [3, 2, 1, 0], [])]),
        ('camera', [('float', 'view_px')], [(1.5,)])])
    # Every type spelling in ASCII, vertex_index as the list's name.
    props = [('int8', 'x'), ('int16', 'y'), ('float64', 'z'), ('uint8', 'a'), ('uint16', 'b'), ('int32', 'c'),
             ('uint32', 'd'), ('float32', 'e')]
    verts = [(0, 0, 0.0, 1, 2, 3, 4, 0.5), (100, 0, 0.0, 1, 2, -3, 4, 0.5), (0, -100, 1e-3, 1, 2, 3, 4, 0.5)]
    yield 'ascii-type-spellings.ply', ply('ascii', [
        ('vertex', props, verts), ('face', [('list', 'uint16', 'uint32', 'vertex_index')], [([0, 1, 2],)])])
    # Malformed on purpose: a pentagon after a triangle, and an index out of range.
    yield 'ascii-bad-faces.ply', ply('ascii', [
        ('vertex', XYZ, SQUARE), ('face', [('list', 'uchar', 'int', 'vertex_indices')],
                                  [([0, 1, 2],), ([0, 1, 2, 3, 0],), ([0, 1, 9],)])])


if __name__ == '__main__':
    for name, data in seeds():
        assert len(data) < 8192, name
        with open(os.path.join(HERE, name), 'wb') as f:
            f.write(data)
        print(name, len(data))
