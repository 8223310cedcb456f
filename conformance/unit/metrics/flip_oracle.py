#!/usr/bin/env python3
"""An independent oracle for the FLIP unit tests: LDR-FLIP and HDR-FLIP written directly from the
published definitions (HPG 2020, EG 2021), in pure Python double precision, with NON-separable 2-D
kernels evaluated point by point from a*sqrt(pi/b)*exp(-pi^2 r^2/b) and the 2-D derivative-of-Gaussian
formulas. It shares no code and no structure with conformance/metrics (which filters separably, in float).

Run it to print the expected values that flip_test.cpp and hdr_flip_test.cpp hold:
    python3 conformance/unit/metrics/flip_oracle.py
The images are built here exactly as the C++ tests build them (same LCG, same sizes).
"""
import math

PPD = 3840.0 * math.pi / 180.0
QC, PC, PT, QF, W = 0.7, 0.4, 0.95, 0.5, 0.082
A1, B1 = (1.0, 1.0, 34.1), (0.0047, 0.0053, 0.04)
A2, B2 = (0.0, 0.0, 13.5), (1e-5, 1e-5, 0.025)
M = ((10135552 / 24577794, 8788810 / 24577794, 4435075 / 24577794),
     (2613072 / 12288897, 8788810 / 12288897, 887015 / 12288897),
     (1425312 / 73733382, 8788810 / 73733382, 70074185 / 73733382))


def mul(m, v):
    return tuple(sum(m[i][j] * v[j] for j in range(3)) for i in range(3))


def inverse(m):
    (a, b, c), (d, e, f), (g, h, i) = m
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return ((( e * i - f * h) / det, -(b * i - c * h) / det, ( b * f - c * e) / det),
            (-(d * i - f * g) / det, ( a * i - c * g) / det, -(a * f - c * d) / det),
            (( d * h - e * g) / det, -(a * h - b * g) / det, ( a * e - b * d) / det))


MINV = inverse(M)
WHITE = mul(M, (1.0, 1.0, 1.0))


def xyz_to_ycxcz(v):
    x, y, z = (v[k] / WHITE[k] for k in range(3))
    return (116 * y - 16, 500 * (x - y), 200 * (y - z))


def ycxcz_to_xyz(v):
    y = (v[0] + 16) / 116
    return ((y + v[1] / 500) * WHITE[0], y * WHITE[1], (y - v[2] / 200) * WHITE[2])


def lab_f(t):
    d = 6 / 29
    return t ** (1 / 3) if t > d ** 3 else t / (3 * d * d) + 4 / 29


def hunt_lab(rgb):
    x, y, z = (c / w for c, w in zip(mul(M, rgb), WHITE))
    L = 116 * lab_f(y) - 16
    a = 500 * (lab_f(x) - lab_f(y))
    b = 200 * (lab_f(y) - lab_f(z))
    return (L, 0.01 * L * a, 0.01 * L * b)


def hyab(p, q):
    return abs(p[0] - q[0]) + math.hypot(p[1] - q[1], p[2] - q[2])


CMAX = hyab(hunt_lab((0, 1, 0)), hunt_lab((0, 0, 1))) ** QC


def colour_term(distance):
    p = distance ** QC
    if p < PC * CMAX:
        return PT / (PC * CMAX) * p
    return PT + (p - PC * CMAX) / (CMAX - PC * CMAX) * (1 - PT)


def csf_kernel(channel, ppd):
    r = math.ceil(3 * math.sqrt(max(B1 + B2) / (2 * math.pi ** 2)) * ppd)
    k = {}
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            r2 = (dx / ppd) ** 2 + (dy / ppd) ** 2
            k[(dx, dy)] = sum(a * math.sqrt(math.pi / b) * math.exp(-math.pi ** 2 * r2 / b)
                              for a, b in ((A1[channel], B1[channel]), (A2[channel], B2[channel])))
    total = sum(k.values())
    return {key: value / total for key, value in k.items()}


def feature_kernels(ppd):
    s = 0.5 * W * ppd
    r = math.ceil(3 * s)
    def normalised(k):
        pos = sum(v for v in k.values() if v > 0)
        neg = -sum(v for v in k.values() if v < 0)
        return {key: (v / pos if v > 0 else v / neg) for key, v in k.items()}
    g = {(x, y): math.exp(-(x * x + y * y) / (2 * s * s)) for y in range(-r, r + 1) for x in range(-r, r + 1)}
    edge_x = normalised({(x, y): -x * v for (x, y), v in g.items()})
    point_x = normalised({(x, y): (x * x / (s * s) - 1) * v for (x, y), v in g.items()})
    transpose = lambda k: {(y, x): v for (x, y), v in k.items()}
    return edge_x, transpose(edge_x), point_x, transpose(point_x)


def correlate(plane, kernel, w, h):
    out = [[0.0] * w for _ in range(h)]
    for y in range(h):
        for x in range(w):
            out[y][x] = sum(v * plane[min(max(y + dy, 0), h - 1)][min(max(x + dx, 0), w - 1)]
                            for (dx, dy), v in kernel.items())
    return out


def ldr_flip(ref, test, ppd=PPD):
    h, w = len(ref), len(ref[0])
    csf = [csf_kernel(c, ppd) for c in range(3)]
    ex, ey, px, py = feature_kernels(ppd)
    def prepare(img):
        ycc = [[xyz_to_ycxcz(mul(M, [min(max(c, 0.0), 1.0) for c in img[y][x]])) for x in range(w)] for y in range(h)]
        filtered = [correlate([[ycc[y][x][c] for x in range(w)] for y in range(h)], csf[c], w, h) for c in range(3)]
        lab = [[hunt_lab([min(max(v, 0.0), 1.0) for v in mul(MINV, ycxcz_to_xyz(
            (filtered[0][y][x], filtered[1][y][x], filtered[2][y][x])))]) for x in range(w)] for y in range(h)]
        lum = [[(ycc[y][x][0] + 16) / 116 for x in range(w)] for y in range(h)]
        e = [correlate(lum, k, w, h) for k in (ex, ey)]
        p = [correlate(lum, k, w, h) for k in (px, py)]
        edge = [[math.hypot(e[0][y][x], e[1][y][x]) for x in range(w)] for y in range(h)]
        point = [[math.hypot(p[0][y][x], p[1][y][x]) for x in range(w)] for y in range(h)]
        return lab, edge, point
    (lr, er, pr), (lt, et, pt_) = prepare(ref), prepare(test)
    out = [[0.0] * w for _ in range(h)]
    for y in range(h):
        for x in range(w):
            dc = colour_term(hyab(lr[y][x], lt[y][x]))
            df = (max(abs(er[y][x] - et[y][x]), abs(pr[y][x] - pt_[y][x])) / math.sqrt(2)) ** QF
            out[y][x] = dc ** (1 - df)
    return out


def aces(x):
    k = (0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14)
    return min(max((k[0] * x * x + k[1] * x + k[2]) / (k[3] * x * x + k[4] * x + k[5]), 0.0), 1.0)


def exposure_range(ref):
    k = (0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14)
    t = 0.85
    c0 = (k[1] - k[4] * t) / (k[0] - k[3] * t)
    c1 = (k[2] - k[5] * t) / (k[0] - k[3] * t)
    x_target = -0.5 * c0 + math.sqrt(0.25 * c0 * c0 - c1)
    lum = sorted(M[1][0] * p[0] + M[1][1] * p[1] + M[1][2] * p[2] for row in ref for p in row)
    n = len(lum)
    pos = 0.5 * (n - 1)
    lo = int(math.floor(pos))
    median = lum[lo] + (pos - lo) * (lum[min(lo + 1, n - 1)] - lum[lo])
    start, stop = math.log2(x_target / lum[-1]), math.log2(x_target / median)
    return start, stop, max(2, math.ceil(stop - start)), x_target


def hdr_flip(ref, test, ppd=PPD):
    start, stop, count, _ = exposure_range(ref)
    step = (stop - start) / (count - 1)
    h, w = len(ref), len(ref[0])
    result = [[0.0] * w for _ in range(h)]
    for i in range(count):
        s = 2 ** (start + i * step)
        tm = lambda img: [[[aces(s * max(c, 0.0)) for c in p] for p in row] for row in img]
        m = ldr_flip(tm(ref), tm(test), ppd)
        result = [[max(result[y][x], m[y][x]) for x in range(w)] for y in range(h)]
    return result, (start, stop, count)


def lcg_image(w, h, seed, scale):
    state = seed
    img = []
    for y in range(h):
        row = []
        for x in range(w):
            px = []
            for c in range(3):
                state = (1103515245 * state + 12345) % (1 << 31)
                px.append(scale * state / (1 << 31))
            row.append(px)
        img.append(row)
    return img


def mean(m):
    return sum(sum(r) for r in m) / (len(m) * len(m[0]))


if __name__ == "__main__":
    print("cmax %.12f" % CMAX)
    g05, g025 = [[[0.5] * 3]], [[[0.25] * 3]]
    print("constant grey 0.5 vs 0.25: %.9f" % colour_term(hyab(hunt_lab((0.5,) * 3), hunt_lab((0.25,) * 3))))
    print("constant red vs blue: %.9f" % colour_term(hyab(hunt_lab((1, 0, 0)), hunt_lab((0, 0, 1)))))

    # One-pixel shift: 32x6, linear grey 0.2 left of the step, 0.8 from column 16 (ref) or 17 (test).
    step = lambda e: [[[0.8] * 3 if x >= e else [0.2] * 3 for x in range(32)] for y in range(6)]
    shift = ldr_flip(step(16), step(17))
    print("shift row 3:", " ".join("%.6f" % v for v in shift[3]))
    print("shift mean %.9f" % mean(shift))

    # Single bright dot: 21x21 linear black, test has white at (10, 10).
    black = [[[0.0] * 3 for x in range(21)] for y in range(21)]
    dot = [[[1.0] * 3 if (x, y) == (10, 10) else [0.0] * 3 for x in range(21)] for y in range(21)]
    d = ldr_flip(black, dot)
    print("dot centre %.9f  (11,10) %.9f  (13,10) %.9f  (0,0) %.9f  mean %.9f" % (d[10][10], d[10][11], d[10][13], d[0][0], mean(d)))

    # General pair: 16x16 LCG image (seed 7) against a perturbed copy (seed 11, amplitude 0.2).
    a = lcg_image(16, 16, 7, 1.0)
    noise = lcg_image(16, 16, 11, 0.2)
    b = [[[min(max(a[y][x][c] + noise[y][x][c] - 0.1, 0.0), 1.0) for c in range(3)] for x in range(16)] for y in range(16)]
    g = ldr_flip(a, b)
    print("general mean %.9f  (5,9) %.9f" % (mean(g), g[9][5]))

    # HDR pair: 12x12 LCG image scaled to [0, 8) (seed 3) against the same image times 1.1 plus a dot.
    hr = lcg_image(12, 12, 3, 8.0)
    ht = [[[v * 1.1 for v in p] for p in row] for row in hr]
    ht[6][6] = [20.0, 20.0, 20.0]
    hm, (start, stop, count) = hdr_flip(hr, ht)
    print("hdr start %.12f stop %.12f count %d mean %.9f" % (start, stop, count, mean(hm)))
    hs, (s2, t2, c2) = hdr_flip(ht, hr)
    print("hdr swapped start %.12f stop %.12f count %d mean %.9f" % (s2, t2, c2, mean(hs)))
    print("x_target %.12f" % exposure_range(hr)[3])
