"""The weak bonds of a case B sample, drawn as lib/src/model/sample.cpp draws them (bond_cohesions):
GSL's mt19937 seeded with sample.weak_seed, a partial Fisher-Yates over the bonds in their
t = 0 order (localisation.fcc_block's order, i < j sorted, as the sample makes them), each
picked bond's cohesion c U[0, 1). numpy's MT19937 with its legacy seeding is the same
generator as GSL's (Matsumoto and Nishimura's init_genrand), so the draw is reproduced
exactly; check_report.py confirms it against the cohesions breaks.csv records."""
import numpy as np

_RANGE = 4294967296  # 2^32: gsl mt19937's outputs lie in [0, 2^32 - 1]


class _Gsl:
    def __init__(self, seed):
        self.bg = np.random.MT19937(0)
        self.bg._legacy_seeding(int(seed) if seed else 4357)  # gsl_rng_set: 0 is taken as 4357
        self.buf, self.k = self.bg.random_raw(4096), 0

    def get(self):
        if self.k == len(self.buf):
            self.buf, self.k = self.bg.random_raw(4096), 0
        v = int(self.buf[self.k]) & 0xFFFFFFFF
        self.k += 1
        return v

    def uniform_int(self, n):  # gsl_rng_uniform_int
        scale = (_RANGE - 1) // n
        while True:
            k = self.get() // scale
            if k < n:
                return k

    def uniform(self):  # gsl_rng_uniform
        return self.get() / _RANGE


def cohesions(n_bonds, c, weak_fraction, seed):
    """Each bond's cohesion (N), in the order of the sample's bonds."""
    out = np.full(n_bonds, float(c))
    n_weak = int(np.floor(weak_fraction * n_bonds + 0.5))  # std::llround of a positive value
    if n_weak == 0:
        return out
    rng = _Gsl(seed)
    order = np.arange(n_bonds)
    for k in range(n_weak):
        pick = k + rng.uniform_int(n_bonds - k)
        order[k], order[pick] = order[pick], order[k]
        out[order[k]] = c * rng.uniform()
    return out
