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


def night_sky_face(face, size=512, seed=20):
    """One face of the night cubemap: a dark gradient, stars, and the moon on +Z's side."""
    rng = np.random.RandomState(seed + face)
    v, u = np.mgrid[0:size, 0:size].astype(float)
    u = (u + 0.5) / size * 2 - 1
    v = (v + 0.5) / size * 2 - 1
    # Cube face to direction (+X -X +Y -Y +Z -Z), GL's convention.
    dirs = {
        0: (np.ones_like(u), -v, -u), 1: (-np.ones_like(u), -v, u),
        2: (u, np.ones_like(u), v), 3: (u, -np.ones_like(u), -v),
        4: (u, -v, np.ones_like(u)), 5: (-u, -v, -np.ones_like(u)),
    }
    dx, dy, dz = dirs[face]
    norm = np.sqrt(dx * dx + dy * dy + dz * dz)
    dx, dy, dz = dx / norm, dy / norm, dz / norm
    up = np.clip(dy, -1, 1)
    rgb = _mix(np.array([0.05, 0.07, 0.14]), np.array([0.008, 0.012, 0.035]), np.clip(up, 0, 1) ** 0.5)
    rgb = np.where((up < 0)[..., None], np.array([0.02, 0.025, 0.04]), rgb)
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
    "grass_blades": grass_blades, "fabric": fabric, "glass": glass,
}
