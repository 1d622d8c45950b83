"""Procedural textures for the default scene, made with numpy: deterministic (fixed seeds) and
tileable (noise is built in the frequency domain, so it wraps at the edges).

Each function returns an (h, w, 4) float array in [0, 1], sRGB-encoded colour plus alpha.
"""

import numpy as np


def _noise(size, scale, seed):
    """Tileable fractal noise in [0, 1]: white noise, low-passed in the frequency domain."""
    rng = np.random.RandomState(seed)
    white = rng.standard_normal((size, size))
    f = np.fft.fft2(white)
    fy = np.fft.fftfreq(size)[:, None]
    fx = np.fft.fftfreq(size)[None, :]
    r = np.sqrt(fx * fx + fy * fy) * size / scale
    f *= 1.0 / (1.0 + r ** 2.2)
    n = np.real(np.fft.ifft2(f))
    n -= n.min()
    n /= max(n.max(), 1e-9)
    return n


def _mix(a, b, t):
    t = t[..., None]
    return a * (1 - t) + b * t


def _rgba(rgb, alpha=None):
    h, w = rgb.shape[:2]
    a = np.ones((h, w, 1)) if alpha is None else alpha[..., None]
    return np.clip(np.concatenate([rgb, a], axis=2), 0, 1)


def grass(size=512, seed=1):
    n1, n2 = _noise(size, 6, seed), _noise(size, 48, seed + 1)
    base = _mix(np.array([0.20, 0.36, 0.12]), np.array([0.38, 0.55, 0.20]), n1)
    blades = _mix(np.array([0.9, 0.9, 0.8]), np.array([1.1, 1.15, 1.0]), n2)
    return _rgba(base * blades)


def dirt(size=512, seed=2):
    n1, n2 = _noise(size, 5, seed), _noise(size, 64, seed + 1)
    base = _mix(np.array([0.36, 0.27, 0.18]), np.array([0.52, 0.41, 0.28]), n1)
    pebbles = (n2 > 0.72).astype(float) * 0.15
    return _rgba(base + pebbles[..., None])


def rock(size=512, seed=3):
    n1, n2 = _noise(size, 8, seed), _noise(size, 40, seed + 1)
    g = 0.35 + 0.3 * n1 + 0.15 * (n2 - 0.5)
    return _rgba(np.stack([g, g * 0.98, g * 0.94], axis=2))


def water(size=512, seed=4):
    n = _noise(size, 10, seed)
    return _rgba(_mix(np.array([0.10, 0.25, 0.38]), np.array([0.22, 0.42, 0.55]), n))


def plaster(size=512, seed=5):
    n = _noise(size, 30, seed)
    g = 0.82 + 0.1 * (n - 0.5)
    return _rgba(np.stack([g, g * 0.96, g * 0.88], axis=2))


def _boards(size, count, seed, dark, light, gap):
    n = _noise(size, 40, seed)
    x = np.arange(size)[None, :].repeat(size, 0)
    board = (x * count // size)
    rng = np.random.RandomState(seed)
    shade = rng.uniform(0.85, 1.1, count)[board]
    grain = _noise(size, 80, seed + 7)[:, :] * 0.25
    col = _mix(dark, light, np.clip(n * 0.6 + grain, 0, 1)) * shade[..., None]
    seam = ((x * count) % size) < size // (count * gap)
    col[seam] *= 0.35
    return _rgba(col)


def wood(size=512, seed=6):
    return _boards(size, 4, seed, np.array([0.30, 0.19, 0.10]), np.array([0.50, 0.34, 0.18]), 20)


def barn_planks(size=512, seed=7):
    return _boards(size, 8, seed, np.array([0.42, 0.10, 0.07]), np.array([0.62, 0.18, 0.12]), 14)


def roof_tiles(size=512, seed=8):
    y, x = np.mgrid[0:size, 0:size].astype(float)
    rows, cols = 16, 12
    fy = (y * rows / size) % 1.0
    shift = ((np.floor(y * rows / size) % 2) * 0.5)
    fx = (x * cols / size + shift) % 1.0
    arc = np.sqrt((fx - 0.5) ** 2 * 4 + fy ** 2)
    edge = np.clip((arc - 0.8) * 6, 0, 1)
    n = _noise(size, 20, seed)
    base = _mix(np.array([0.55, 0.20, 0.12]), np.array([0.70, 0.30, 0.18]), n)
    return _rgba(base * (1 - 0.45 * edge[..., None]) * (0.75 + 0.25 * fy[..., None]))


def bark(size=512, seed=9):
    n = _noise(size, 12, seed)
    streak = _noise(size, 90, seed + 1)
    y, x = np.mgrid[0:size, 0:size]
    stretched = np.roll(streak, 0, axis=0)
    g = 0.5 * n + 0.5 * stretched
    return _rgba(_mix(np.array([0.16, 0.11, 0.07]), np.array([0.34, 0.25, 0.16]), g))


def birch_bark(size=512, seed=10):
    n = _noise(size, 16, seed)
    marks = (_noise(size, 24, seed + 1) > 0.72).astype(float)
    g = 0.85 + 0.1 * (n - 0.5) - 0.65 * marks
    return _rgba(np.stack([g, g * 0.98, g * 0.94], axis=2))


def _cards(size, seed, count, radius, colors, elongate=1.0, thin=False):
    """Leaf clusters on a transparent card: alpha-cut foliage."""
    rng = np.random.RandomState(seed)
    y, x = np.mgrid[0:size, 0:size].astype(float) / size
    alpha = np.zeros((size, size))
    rgb = np.zeros((size, size, 3))
    for _ in range(count):
        cx, cy = rng.uniform(0.1, 0.9, 2)
        # Leaves near the card's middle, sparser at its edges: a crown's silhouette.
        if (cx - 0.5) ** 2 + (cy - 0.5) ** 2 > 0.16:
            continue
        ang = rng.uniform(0, np.pi)
        r = radius * rng.uniform(0.6, 1.3)
        dx, dy = x - cx, y - cy
        u = dx * np.cos(ang) + dy * np.sin(ang)
        v = -dx * np.sin(ang) + dy * np.cos(ang)
        shape = (u / (r * elongate)) ** 2 + (v / (r * (0.18 if thin else 0.55))) ** 2
        inside = shape < 1.0
        c = colors[rng.randint(len(colors))] * rng.uniform(0.8, 1.15)
        rgb[inside] = c
        alpha[inside] = 1.0
    return _rgba(rgb, alpha)


def leaves(size=512, seed=11):
    cols = [np.array([0.16, 0.34, 0.09]), np.array([0.22, 0.42, 0.12]), np.array([0.12, 0.28, 0.08])]
    return _cards(size, seed, 900, 0.035, cols)


def birch_leaves(size=512, seed=12):
    cols = [np.array([0.40, 0.58, 0.18]), np.array([0.52, 0.66, 0.22]), np.array([0.34, 0.50, 0.14])]
    return _cards(size, seed, 800, 0.028, cols)


def pine_needles(size=512, seed=13):
    cols = [np.array([0.08, 0.22, 0.10]), np.array([0.11, 0.28, 0.12]), np.array([0.06, 0.18, 0.09])]
    return _cards(size, seed, 2600, 0.05, cols, elongate=1.0, thin=True)


def grass_blades(size=512, seed=14):
    rng = np.random.RandomState(seed)
    y, x = np.mgrid[0:size, 0:size].astype(float) / size
    alpha = np.zeros((size, size))
    rgb = np.zeros((size, size, 3))
    for _ in range(140):
        bx = rng.uniform(0.05, 0.95)
        top = rng.uniform(0.05, 0.5)
        lean = rng.uniform(-0.15, 0.15)
        t = np.clip((1 - y - (1 - 1)) , 0, 1)
        center = bx + lean * (1 - y)
        width = 0.012 * np.clip((y - top) / (1 - top), 0, 1)
        inside = (np.abs(x - center) < width) & (y > top)
        c = np.array([0.25, 0.45, 0.14]) * rng.uniform(0.8, 1.2)
        rgb[inside] = c * (0.6 + 0.4 * (1 - y[inside]))[:, None]
        alpha[inside] = 1.0
    return _rgba(rgb, alpha)


def fabric(size=512, seed=15):
    x = np.arange(size)[None, :].repeat(size, 0)
    stripes = (x * 8 // size) % 4
    palette = np.array([[0.80, 0.12, 0.10], [0.95, 0.80, 0.20], [0.15, 0.35, 0.75], [0.95, 0.93, 0.88]])
    n = _noise(size, 60, seed)
    return _rgba(palette[stripes] * (0.9 + 0.15 * n[..., None]))


def glass(size=512, seed=16):
    n = _noise(size, 4, seed)
    return _rgba(_mix(np.array([0.35, 0.50, 0.62]), np.array([0.55, 0.70, 0.80]), n))


def face_directions(face, size):
    """The unit view direction of every texel of a cube face (+X -X +Y -Y +Z -Z, GL's convention),
    rows top first as the images are stored: three (size, size) arrays."""
    v, u = np.mgrid[0:size, 0:size].astype(float)
    u = (u + 0.5) / size * 2 - 1
    v = (v + 0.5) / size * 2 - 1
    dirs = {
        0: (np.ones_like(u), -v, -u), 1: (-np.ones_like(u), -v, u),
        2: (u, np.ones_like(u), v), 3: (u, -np.ones_like(u), -v),
        4: (u, -v, np.ones_like(u)), 5: (-u, -v, -np.ones_like(u)),
    }
    dx, dy, dz = dirs[face]
    norm = np.sqrt(dx * dx + dy * dy + dz * dz)
    return dx / norm, dy / norm, dz / norm


def ground_haze(faces, ground=(0.78, 0.80, 0.74), depth=0.35):
    """Replaces what a cube map shows below the horizon (a sky render's black ground, or nothing)
    with haze: each direction takes the horizon's colour at its own azimuth, fading towards a
    dimmer, greyer `ground` tint (a multiplier of the horizon colour) as it looks further down,
    so that wherever the terrain lets the sky through below the horizon it reads as distant
    land in the air, never as a dark band. `faces`: six (h, w, 4) arrays, rows top first;
    returns new arrays."""
    size = faces[0].shape[0]
    # The horizon's colour by azimuth: the rows just above the middle of the four side faces,
    # averaged, then smoothed along the horizon (a few-sample render is noisy texel to texel).
    bins = 720
    acc = np.zeros((bins, 3))
    cnt = np.zeros(bins)
    for face in (0, 1, 4, 5):
        dx, dy, dz = face_directions(face, size)
        for row in range(size // 2 - 6, size // 2):
            az = ((np.arctan2(dz[row], dx[row]) / (2 * np.pi)) % 1.0 * bins).astype(int) % bins
            np.add.at(acc, az, faces[face][row, :, :3])
            np.add.at(cnt, az, 1)
    filled = cnt > 0
    idx = np.arange(bins)
    horizon = np.stack([np.interp(idx, idx[filled], acc[filled, c] / cnt[filled], period=bins) for c in range(3)], axis=1)
    kernel = np.ones(15) / 15
    horizon = np.stack([np.convolve(np.concatenate([horizon[-7:, c], horizon[:, c], horizon[:7, c]]), kernel, "valid")
                        for c in range(3)], axis=1)
    out = []
    for face, img in enumerate(faces):
        img = img.copy()
        dx, dy, dz = face_directions(face, size)
        below = dy < 0
        if below.any():
            az = ((np.arctan2(dz, dx) / (2 * np.pi)) % 1.0 * bins).astype(int) % bins
            t = np.clip(-dy / depth, 0, 1) ** 0.7
            col = horizon[az] * (1 - t[..., None] * (1 - np.array(ground)))
            # Blend over the texels nearest the horizon, so no seam shows there.
            w = np.clip(-dy / 0.004, 0, 1)[..., None]
            img[..., :3] = np.where(below[..., None], img[..., :3] * (1 - w) + col * w, img[..., :3])
        out.append(img)
    return out


def hills(size=512, seed=17):
    """The far terrain's grass: meadow greens mottled at the scale of fields and copses, seen from
    hundreds of metres (the valley's grass tiles every 4 m; this one every 96 m)."""
    n1, n2, n3 = _noise(size, 3, seed), _noise(size, 14, seed + 1), _noise(size, 60, seed + 2)
    base = _mix(np.array([0.22, 0.36, 0.13]), np.array([0.36, 0.50, 0.19]), n1)
    base = _mix(base, np.array([0.15, 0.26, 0.10]), np.clip((n2 - 0.55) * 3.0, 0, 1))  # darker copses
    base = _mix(base, np.array([0.46, 0.52, 0.26]), np.clip((n2 - 0.25) * -4.0, 0, 1))  # dry patches
    rgb = base * (0.92 + 0.16 * n3)[..., None]
    # On average the valley's grass, so that where the two meet no seam shows.
    rgb *= grass(size, 1)[..., :3].reshape(-1, 3).mean(0) / rgb.reshape(-1, 3).mean(0)
    return _rgba(rgb)


def mountain(size=512, seed=18):
    """Bare rock of the distant mountains: grey strata with lichen, tiling every 40 m."""
    n1, n2 = _noise(size, 4, seed), _noise(size, 30, seed + 1)
    y = np.mgrid[0:size, 0:size][0].astype(float) / size
    strata = 0.5 + 0.5 * np.sin(2 * np.pi * (y * 6 + 0.8 * n1))
    g = 0.38 + 0.16 * strata + 0.14 * (n2 - 0.5)
    rgb = np.stack([g, g * 0.98, g * 0.93], axis=2)
    rgb = _mix(rgb, np.array([0.30, 0.36, 0.22]), np.clip((n1 - 0.6) * 2.5, 0, 1))
    return _rgba(rgb)


def impostor(triangles, textures_by_name, size=512, supersample=2):
    """A tree's far form: its albedo seen from the front (+Z, looking along -Z) in the left half
    and from the side (+X, looking along -X) in the right half of one (size, size, 4) image, alpha
    the coverage, for a crossed pair of cards (blender/author_countryside.py). Rendered here by
    a small z-buffered rasteriser, so it is deterministic and needs no render engine.

    triangles: [(positions (3, 3) in viewer space, uvs (3, 2), texture name)], the prototype at
    its origin. Alpha below 0.5 is cut, as the viewer cuts it. Texels further back are shaded
    darker: the crown's inside is in its own shade."""
    pos = np.array([t[0] for t in triangles], dtype=float)
    lo, hi = pos.reshape(-1, 3).min(axis=0), pos.reshape(-1, 3).max(axis=0)
    half_w = max(abs(lo[0]), abs(hi[0]), abs(lo[2]), abs(hi[2]))
    views = []
    for view in ("front", "side"):
        w, h = size // 2 * supersample, size * supersample
        color = np.zeros((h, w, 3))
        alpha = np.zeros((h, w))
        depth = np.full((h, w), -np.inf)
        for p, uv, tex_name in triangles:
            p = np.asarray(p, dtype=float)
            uv = np.asarray(uv, dtype=float)
            tex = textures_by_name[tex_name]
            th, tw = tex.shape[:2]
            sx = p[:, 0] if view == "front" else -p[:, 2]
            sz = p[:, 2] if view == "front" else p[:, 0]  # larger is nearer the viewer
            px = (sx + half_w) / (2 * half_w) * w
            py = (hi[1] - p[:, 1]) / (hi[1] - lo[1]) * h
            x0, x1 = int(max(np.floor(px.min()), 0)), int(min(np.ceil(px.max()), w))
            y0, y1 = int(max(np.floor(py.min()), 0)), int(min(np.ceil(py.max()), h))
            if x1 <= x0 or y1 <= y0:
                continue
            gy, gx = np.mgrid[y0:y1, x0:x1].astype(float) + 0.5
            d = (py[1] - py[2]) * (px[0] - px[2]) + (px[2] - px[1]) * (py[0] - py[2])
            if abs(d) < 1e-9:
                continue  # seen edge-on
            b0 = ((py[1] - py[2]) * (gx - px[2]) + (px[2] - px[1]) * (gy - py[2])) / d
            b1 = ((py[2] - py[0]) * (gx - px[2]) + (px[0] - px[2]) * (gy - py[2])) / d
            b2 = 1 - b0 - b1
            inside = (b0 >= 0) & (b1 >= 0) & (b2 >= 0)
            if not inside.any():
                continue
            z = b0 * sz[0] + b1 * sz[1] + b2 * sz[2]
            u = b0 * uv[0, 0] + b1 * uv[1, 0] + b2 * uv[2, 0]
            v = b0 * uv[0, 1] + b1 * uv[1, 1] + b2 * uv[2, 1]
            tx = np.clip((u % 1.0) * tw, 0, tw - 1).astype(int)
            ty = np.clip((1.0 - v % 1.0) * th, 0, th - 1).astype(int)  # rows top first, v up
            texel = tex[ty, tx]
            region = depth[y0:y1, x0:x1]
            win = inside & (texel[..., 3] >= 0.5) & (z > region)
            region[win] = z[win]
            color[y0:y1, x0:x1][win] = texel[..., :3][win]
            alpha[y0:y1, x0:x1][win] = 1.0
        # Shade by depth: the far side of the crown darker.
        near = np.where(alpha > 0, (depth + half_w) / (2 * half_w), 0)
        color *= (0.62 + 0.38 * np.clip(near, 0, 1))[..., None]
        # Down to the final size: coverage as alpha, colour averaged over the covered samples.
        s = supersample
        cov = alpha.reshape(h // s, s, w // s, s).mean(axis=(1, 3))
        col = (color * alpha[..., None]).reshape(h // s, s, w // s, s, 3).sum(axis=(1, 3))
        col /= np.maximum(alpha.reshape(h // s, s, w // s, s).sum(axis=(1, 3)), 1e-9)[..., None]
        # Uncovered texels take their neighbours' colour, so filtering at the cut edge and in the
        # coarse mips blends leaves with leaves, not with black.
        have = cov > 0
        for _ in range(16):
            if have.all():
                break
            acc = np.zeros_like(col)
            n = np.zeros(cov.shape)
            for dy_, dx_ in ((0, 1), (0, -1), (1, 0), (-1, 0)):
                sh = np.roll(np.roll(have, dy_, 0), dx_, 1)
                acc += np.roll(np.roll(col * have[..., None], dy_, 0), dx_, 1)
                n += sh
            grow = ~have & (n > 0)
            col[grow] = acc[grow] / n[grow][:, None]
            have = have | grow
        views.append(_rgba(col, cov))
    return np.concatenate(views, axis=1), (float(half_w), float(lo[1]), float(hi[1]))


def night_sky_face(face, size=512, seed=20):
    """One face of the night cubemap: a dark gradient, stars, and the moon on +Z's side. Below
    the horizon: the horizon's colour (ground_haze() is applied to the six faces)."""
    rng = np.random.RandomState(seed + face)
    dx, dy, dz = face_directions(face, size)
    up = np.clip(dy, -1, 1)
    rgb = _mix(np.array([0.05, 0.07, 0.14]), np.array([0.008, 0.012, 0.035]), np.clip(up, 0, 1) ** 0.5)
    stars = (rng.uniform(0, 1, (size, size)) > 0.9975) & (up > 0.02)
    bright = rng.uniform(0.5, 1.0, (size, size))
    rgb[stars] = bright[stars][:, None] * np.array([0.95, 0.95, 1.0])
    moon = np.array([0.35, 0.55, 0.76])
    moon /= np.linalg.norm(moon)
    c = dx * moon[0] + dy * moon[1] + dz * moon[2]
    disc = c > 0.9992
    glow = np.clip((c - 0.995) / 0.005, 0, 1) ** 2 * 0.25
    rgb = rgb + glow[..., None] * np.array([0.8, 0.85, 1.0])
    rgb[disc] = np.array([0.95, 0.93, 0.85])
    return _rgba(rgb)


ALL = {
    "grass": grass, "dirt": dirt, "rock": rock, "water": water, "plaster": plaster, "wood": wood,
    "barn_planks": barn_planks, "roof_tiles": roof_tiles, "bark": bark, "birch_bark": birch_bark,
    "leaves": leaves, "birch_leaves": birch_leaves, "pine_needles": pine_needles,
    "grass_blades": grass_blades, "fabric": fabric, "glass": glass, "hills": hills, "mountain": mountain,
}
