"""Particle buffer: growth by doubling, swap-remove, static particles, restart files."""

import numpy as np
import pytest

from vortexhub.core.vpm.field import ParticleField, ParticleFieldFull


def _rows(k, start=0):
    i = np.arange(start, start + k, dtype=float)
    return np.stack([i, 2 * i, 3 * i], 1), np.stack([i, -i, i + 1], 1), 0.1 + 0.01 * i


def test_growth_by_doubling_keeps_contents():
    f = ParticleField(capacity=4)
    for k in range(5):
        x, g, s = _rows(3, 3 * k)
        f.add(x, g, s)
    assert f.n == 15 and f.capacity == 16
    x, g, s = _rows(15)
    assert np.array_equal(f.x, x) and np.array_equal(f.gamma, g) and np.array_equal(f.sigma, s)
    assert np.allclose(f.vol, 4 / 3 * np.pi * s ** 3)
    assert f.x.base is not None and f.view("x").shape == (15, 3)


def test_swap_remove():
    f = ParticleField(capacity=8)
    x, g, s = _rows(8)
    f.add(x, g, s)
    f.remove([1, 6])
    # the last particle (7) fills hole 1; 6 was in the removed tail
    assert f.n == 6
    assert f.x[:, 0].tolist() == [0, 7, 2, 3, 4, 5]
    f.remove([5, 0])
    assert f.x[:, 0].tolist() == [4, 7, 2, 3]
    with pytest.raises(IndexError):
        f.remove([4])


def test_static_particles_cleared():
    f = ParticleField()
    x, g, s = _rows(5)
    f.add(x, g, s)
    f.add(*_rows(3, 5), static=True)
    f.add(*_rows(2, 8))
    assert f.n_static == 3
    f.clear_static()
    assert f.n == 7 and f.n_static == 0
    assert sorted(f.x[:, 0].tolist()) == [0, 1, 2, 3, 4, 8, 9]


def test_save_load_roundtrip(tmp_path):
    f = ParticleField(capacity=2, max_particles=100)
    f.add(*_rows(5))
    f.u[...] = np.arange(15.0).reshape(5, 3)
    f.meta.update(step=3.0, t_s=0.25)
    path = f.save(tmp_path / "restart.npz")
    g = ParticleField.load(path)
    assert g.n == 5 and g.max_particles == 100 and g.meta == {"step": 3.0, "t_s": 0.25}
    for name in ("x", "gamma", "sigma", "vol", "circulation", "static", "u", "J"):
        assert np.array_equal(g.view(name), f.view(name))


def test_errors():
    f = ParticleField(max_particles=4)
    with pytest.raises(ValueError, match="core sizes sigma must be > 0"):
        f.add(np.zeros((1, 3)), np.zeros((1, 3)), 0.0)
    with pytest.raises(ValueError, match="gamma has 2 rows, x has 1"):
        f.add(np.zeros((1, 3)), np.zeros((2, 3)), 1.0)
    with pytest.raises(ParticleFieldFull, match="exceeds max_particles = 4"):
        f.add(np.zeros((5, 3)), np.zeros((5, 3)), 1.0)
    with pytest.raises(KeyError, match="no particle column 'speed'"):
        f.view("speed")
