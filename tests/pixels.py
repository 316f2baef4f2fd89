"""pixels.py - the pixels of a figure, decoded with the standard library only (zlib), for the tests that
check what a figure shows rather than that it exists:

  png_rgb(path)        -> (width, height, rows): rows[y][x] = (r, g, b) of an 8-bit PNG (colour types 2, 6, 3
                          with its palette; no interlacing), y from the top
  gif_frames(path)     -> (width, height, frames): frames[i][y][x] = (r, g, b) of each frame of a GIF87a/89a,
                          composed as a viewer shows it (a frame's transparent pixels keep the previous
                          frame's; disposal methods 0/1 only, the ones gnuplot's gif terminal writes; an
                          index past the colour table black, as viewers show it)

Run as a command it prints the colour of pixels: `python3 pixels.py FILE.png X Y [X Y ...]` (one "r g b"
line per pixel), `python3 pixels.py FILE.gif --frame I X Y ...` (frame I of the GIF), or
`python3 pixels.py FILE.gif --count I RRGGBB` (how many pixels of frame I have that colour).
"""
import struct
import sys
import zlib


def png_rgb(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, palette = 8, b"", None
    width = height = depth = ctype = None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 3, 6) or interlace:
                raise ValueError(f"{path}: PNG depth {depth}, colour type {ctype}, interlace {interlace} not handled")
        elif kind == b"PLTE":
            palette = [tuple(body[i : i + 3]) for i in range(0, len(body), 3)]
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    bpp = {2: 3, 3: 1, 6: 4}[ctype]
    raw = zlib.decompress(idat)
    stride = width * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(height):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        prev = line
        if ctype == 3:
            rows.append([palette[v] for v in line])
        else:
            rows.append([tuple(line[x * bpp : x * bpp + 3]) for x in range(width)])
    return width, height, rows


def _lzw(data, min_size, npix):
    """The pixel indices of one GIF image's LZW data (sub-blocks already joined)."""
    clear, end = 1 << min_size, (1 << min_size) + 1
    out = []
    size, table, prev = min_size + 1, None, None
    bits = nbits = 0
    pos = 0

    def reset():
        return [[i] for i in range(clear)] + [None, None]

    table = reset()
    while len(out) < npix:
        while nbits < size:
            if pos >= len(data):
                return out
            bits |= data[pos] << nbits
            nbits += 8
            pos += 1
        code = bits & ((1 << size) - 1)
        bits >>= size
        nbits -= size
        if code == clear:
            table, size, prev = reset(), min_size + 1, None
            continue
        if code == end:
            break
        if prev is None:
            entry = table[code]
        elif code < len(table):
            entry = table[code]
            table.append(prev + entry[:1])
        else:  # the code being defined: prev + its own first index
            entry = prev + prev[:1]
            table.append(entry)
        out.extend(entry)
        prev = entry
        if len(table) == (1 << size) and size < 12:
            size += 1
    return out


def gif_frames(path):
    with open(path, "rb") as f:
        d = f.read()
    if d[:6] not in (b"GIF87a", b"GIF89a"):
        raise ValueError(f"{path}: not a GIF")
    width, height, flags = struct.unpack("<HHB", d[6:11])
    pos = 13
    gct = None
    if flags & 0x80:
        n = 3 << ((flags & 7) + 1)
        gct = [tuple(d[pos + i : pos + i + 3]) for i in range(0, n, 3)]
        pos += n
    canvas = [[(0, 0, 0)] * width for _ in range(height)]
    frames, transparent = [], None
    while pos < len(d):
        b = d[pos]
        pos += 1
        if b == 0x3B:
            break
        if b == 0x21:  # extension: the graphic control one says which index is transparent
            label = d[pos]
            pos += 1
            first = True
            while d[pos]:
                n = d[pos]
                if label == 0xF9 and first:
                    transparent = d[pos + 4] if d[pos + 1] & 1 else None
                first = False
                pos += n + 1
            pos += 1
        elif b == 0x2C:
            x0, y0, w, h, fl = struct.unpack("<HHHHB", d[pos : pos + 9])
            pos += 9
            table = gct
            if fl & 0x80:
                n = 3 << ((fl & 7) + 1)
                table = [tuple(d[pos + i : pos + i + 3]) for i in range(0, n, 3)]
                pos += n
            if fl & 0x40:
                raise ValueError(f"{path}: interlaced frames not handled")
            min_size = d[pos]
            pos += 1
            chunks = []
            while d[pos]:
                chunks.append(d[pos + 1 : pos + 1 + d[pos]])
                pos += d[pos] + 1
            pos += 1
            idx = _lzw(b"".join(chunks), min_size, w * h)
            for k, v in enumerate(idx[: w * h]):
                if v != transparent:  # an index past the colour table: black, as viewers show it
                    canvas[y0 + k // w][x0 + k % w] = table[v] if v < len(table) else (0, 0, 0)
            frames.append([row[:] for row in canvas])
            transparent = None
        else:
            raise ValueError(f"{path}: unexpected block 0x{b:02x} at byte {pos - 1}")
    return width, height, frames


def main(argv):
    path = argv[1]
    if path.endswith(".gif"):
        _, _, frames = gif_frames(path)
        if argv[2] == "--count":
            want = tuple(int(argv[4][i : i + 2], 16) for i in (0, 2, 4))
            print(sum(p == want for row in frames[int(argv[3])] for p in row))
            return 0
        rows, rest = frames[int(argv[3])], argv[4:]
    else:
        _, _, rows = png_rgb(path)
        rest = argv[2:]
    for x, y in zip(rest[::2], rest[1::2]):
        print(*rows[int(y)][int(x)])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
