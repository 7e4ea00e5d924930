"""FastSLAM-style landmark mapping from PDR walks and landmark sightings (paper, section II).

Each of M particles carries its own trajectory hypothesis, drawn from the PDR motion
model (step-length scale and noise, heading bias, heading noise, extra noise at turns),
and its own estimate of every landmark (x, y, phi, wl, wr). A sighting is turned into
the world frame with the particle's pose; a first sighting initialises the landmark, a
re-sighting weights the particle by how well it agrees and refines the estimate.
Because the sighting is linear in world coordinates with isotropic noise, each
landmark's Kalman filter has a scalar covariance shared by all particles; only the
means are per particle. Particles are resampled when the effective sample size drops.

A hallway walk starts from a fix of its start pose, around which the particles spread:
at an entrance a good one; otherwise ``match_start`` fits the walk's dead-reckoned path
rigidly to the mapped landmarks it sees (all of them, positions and wall orientations,
so that no single landmark's error places the walk). The re-sightings then weight the
particles by their consistency with the map so far, so later walks are aligned to the
map the early walks built and the map keeps those walks' turn errors: the structured
distortion of a crowdsourced map. A room walk starts at its door: it is placed by the
particle's own estimate of the door.
"""

from __future__ import annotations

import numpy as np

from floored.sim.geometry import wrap_half_pi
from floored.sim.noise import NoiseModel
from floored.sim.pdr import Steps
from floored.sim.sightings import Sighting

DEG = np.pi / 180.0


def _rotate(v: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Rotate vector(s) ``v`` (2,) or (M, 2) by angles ``h`` (M,): result (M, 2)."""
    c, s = np.cos(h), np.sin(h)
    v = np.broadcast_to(v, (len(h), 2))
    return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]], axis=1)


def _rotate_each(v: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Rotate each row of ``v`` (K, 2) by its own angle ``h`` (K,)."""
    c, s = np.cos(h), np.sin(h)
    return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]], axis=1)


class LandmarkFilter:
    """The particle set: landmark estimates, log weights and per-walk trajectories."""

    def __init__(
        self, n_landmarks: int, n_particles: int, noise: NoiseModel, rng: np.random.Generator
    ) -> None:
        m, n = n_particles, n_landmarks
        self.m, self.noise, self.rng = m, noise, rng
        self.mu = np.zeros((m, n, 2))
        self.phi = np.zeros((m, n))
        self.wl = np.zeros((m, n))
        self.wr = np.zeros((m, n))
        self.var = np.zeros(n)  # position variance (per axis), shared by all particles
        self.phi_var = np.zeros(n)
        self.wl_var = np.zeros(n)
        self.wr_var = np.zeros(n)
        self.known = np.zeros(n, dtype=bool)
        self.logw = np.zeros(m)
        self.trajectories: list[np.ndarray] = []  # per walk (M, n+1, 2), end-of-walk order
        self.ancestry: list[list[np.ndarray]] = []  # per walk, its resampling indices
        self.headings0: list[np.ndarray] = []  # per walk, each particle's starting heading
        self.shape_of: list[int | None] = []  # per loop walk, the particle that closes best
        self.resamples = 0
        # state of the walk being processed
        self._traj = np.zeros((m, 1, 2))
        self._head = np.zeros((m, 1))
        self._scale = np.ones(m)
        self._bias = np.zeros(m)
        self._events: list[np.ndarray] = []

    # ----------------------------------------------------------------- walks
    def process_walk(
        self,
        steps: Steps,
        sightings: list[Sighting],
        start: tuple[np.ndarray, float] | None,
        loop: bool = False,
    ) -> None:
        """Run one walk: move the particles along it and apply its sightings in order.

        ``start``: a rough fix of the walk's start pose (position, heading), around which
        the particles spread by the prior's noise. Without it the walk is placed by its
        first sighting of an already mapped landmark (a room walk by its door).
        ``loop``: the walk returns to that landmark (a room walk). Seeing it again tells
        how well each particle's walk closes, but nothing about the map (both ends hang on
        the same estimate), so it only picks the walk's shape for the output trace and
        neither weights the particles nor moves the landmark.
        """
        nz, m = self.noise, self.m
        self._traj = np.zeros((m, steps.n + 1, 2))
        self._head = np.zeros((m, steps.n + 1))
        self._scale = 1.0 + self.rng.normal(0.0, nz.pf_scale_sd, m)
        self._bias = self.rng.normal(0.0, nz.pf_bias_sd * DEG, m)
        self._events = []
        sightings = sorted(sightings, key=lambda s: s.step)
        anchor = None
        if start is None:
            anchor = next((s for s in sightings if self.known[s.landmark]), None)
            if anchor is None:
                raise ValueError("a walk without a start fix must see a mapped landmark")
            self._move(steps, 0, anchor.step)  # in the walk's own frame
            self._place_by(steps, anchor)
            k = anchor.step
        else:
            pos = start[0] + self.rng.normal(0.0, nz.prior_pos_sd, (m, 2))
            off = start[1] - steps.theta[0] + self.rng.normal(0.0, nz.prior_heading_sd * DEG, m)
            self._traj[:, 0] = pos
            self._head[:, 0] = off + steps.theta[0]
            k = 0
        closing = loop and anchor is not None
        early = [s for s in sightings if s.step <= k and s is not anchor]
        later = [s for s in sightings if s.step > k]
        for s in early:
            self._apply(s)
        if early:
            self._maybe_resample()
        closure = np.zeros(m)
        for s in later:
            self._move(steps, k, s.step)
            k = s.step
            if closing and s.landmark == anchor.landmark:
                closure += self._closure(s)
                continue
            self._apply(s)
            self._maybe_resample()
        self._move(steps, k, steps.n)
        self.trajectories.append(self._traj.astype(np.float32))
        self.headings0.append(self._head[:, 0].copy())
        self.shape_of.append(int(np.argmax(closure)) if closing else None)
        self.ancestry.append(self._events)

    def _closure(self, s: Sighting) -> np.ndarray:
        """Log-likelihood of each particle's walk ending where it sees landmark ``s`` again."""
        h = self._head[:, s.step]
        z = self._traj[:, s.step] + _rotate(s.rel, h)
        r = self.var[s.landmark] + s.rel_sd**2
        dphi = wrap_half_pi(h + s.rel_phi - self.phi[:, s.landmark])
        r_phi = self.phi_var[s.landmark] + (self.noise.sight_phi_sd * DEG) ** 2
        return -0.5 * ((z - self.mu[:, s.landmark]) ** 2).sum(axis=1) / r - 0.5 * dphi**2 / r_phi

    def _move(self, steps: Steps, k0: int, k1: int) -> None:
        """Extend every particle's trajectory from point k0 to k1 with sampled motion noise."""
        if k1 <= k0:
            return
        nz, m = self.noise, self.m
        ks = np.arange(k0 + 1, k1 + 1)
        w = len(ks)
        dh = self._bias[:, None] + self.rng.normal(0.0, nz.pf_heading_sd * DEG, (m, w))
        dh += steps.turn[ks - 1][None, :] * self.rng.normal(0.0, nz.pf_turn_sd * DEG, (m, w))
        off = (self._head[:, k0] - steps.theta[k0])[:, None] + np.cumsum(dh, axis=1)
        h = off + steps.theta[ks][None, :]
        ell = steps.length[ks - 1][None, :] * self._scale[:, None]
        ell = ell + self.rng.normal(0.0, nz.pf_step_sd, (m, w))
        d = np.stack([ell * np.cos(h), ell * np.sin(h)], axis=2)
        self._traj[:, ks] = self._traj[:, k0][:, None, :] + np.cumsum(d, axis=1)
        self._head[:, ks] = h

    def _place_by(self, steps: Steps, s: Sighting) -> None:
        """Rigidly move the walk so far so that point ``s.step`` sees its known landmark."""
        nz, m, j, k = self.noise, self.m, s.landmark, s.step
        base = self.phi[:, j] - s.rel_phi
        side = np.round((s.compass - base) / np.pi)
        h = base + side * np.pi + self.rng.normal(0.0, nz.sight_phi_sd * DEG, m)
        rel = s.rel + self.rng.normal(0.0, s.rel_sd, (m, 2))
        p = self.mu[:, j] - _rotate(rel, h)
        alpha = h - self._head[:, k]
        local = self._traj[:, : k + 1] - self._traj[:, k][:, None, :]
        c, sn = np.cos(alpha)[:, None], np.sin(alpha)[:, None]
        x = c * local[..., 0] - sn * local[..., 1]
        y = sn * local[..., 0] + c * local[..., 1]
        self._traj[:, : k + 1] = p[:, None, :] + np.stack([x, y], axis=2)
        self._head[:, : k + 1] += alpha[:, None]

    def match_start(
        self, steps: Steps, sightings: list[Sighting]
    ) -> tuple[np.ndarray, float] | None:
        """Start pose that best fits the walk to the mapped landmarks it sees (None: none).

        Only the walk's first stretch is fitted, so that its own later turn errors do not
        bend the fit: the mapped landmarks seen before its first turn when there are
        ``match_landmarks`` of them, else its first ``match_landmarks`` mapped landmarks.
        The walk is dead-reckoned as measured (its own frame); the rotation is the
        precision-weighted mean of the wall-orientation matches (each known mod pi, the
        side picked by the compass) and, with two or more landmarks, the rotation of a
        Procrustes fit of the sighting positions; the translation matches the centroids.
        """
        nz = self.noise
        known = sorted((s for s in sightings if self.known[s.landmark]), key=lambda s: s.step)
        if not known:
            return None
        turns = np.flatnonzero(steps.turn)
        first_turn = int(turns[0]) if len(turns) else steps.n + 1
        straight = [s for s in known if s.step < first_turn]
        if len({s.landmark for s in straight}) >= nz.match_landmarks:
            known = straight
        else:
            distinct: list[int] = []
            for i, s in enumerate(known):
                if s.landmark not in distinct:
                    distinct.append(s.landmark)
                if len(distinct) > nz.match_landmarks:
                    known = known[:i]
                    break
        d = steps.length[:, None] * np.stack([np.cos(steps.theta[1:]), np.sin(steps.theta[1:])], 1)
        path = np.vstack([np.zeros(2), np.cumsum(d, axis=0)])
        w = self.weights()
        ks = np.array([s.step for s in known])
        js = np.array([s.landmark for s in known])
        th = steps.theta[ks]
        z = path[ks] + _rotate_each(np.array([s.rel for s in known]), th)
        mp = np.einsum("m,mnk->nk", w, self.mu[:, js])
        mphi = 0.5 * np.angle(w @ np.exp(2j * self.phi[:, js]))
        comp = np.array([s.compass for s in sightings]) - steps.theta[[s.step for s in sightings]]
        a0 = float(np.angle(np.exp(1j * comp).mean()))
        raw = mphi - (th + np.array([s.rel_phi for s in known]))
        a_phi = a0 + wrap_half_pi(raw - a0)  # each match's rotation, on the compass's side
        a_phi = a0 + float(np.angle(np.exp(1j * (a_phi - a0)).mean()))
        prec_phi = len(known) / (nz.match_phi_sd * DEG) ** 2
        zc, mc = z - z.mean(axis=0), mp - mp.mean(axis=0)
        spread = float((zc**2).sum())
        alpha = a_phi
        if len(set(js.tolist())) >= 2 and spread > 1e-6:
            cross = float((zc[:, 0] * mc[:, 1] - zc[:, 1] * mc[:, 0]).sum())
            dot = float((zc * mc).sum())
            a_pos = a_phi + float(np.angle(np.exp(1j * (np.arctan2(cross, dot) - a_phi))))
            prec_pos = spread / nz.match_pos_sd**2
            alpha = (prec_phi * a_phi + prec_pos * a_pos) / (prec_phi + prec_pos)
        c, sn = np.cos(alpha), np.sin(alpha)
        zr = z.mean(axis=0)
        start = mp.mean(axis=0) - np.array([c * zr[0] - sn * zr[1], sn * zr[0] + c * zr[1]])
        return start, float(alpha + steps.theta[0])

    # ------------------------------------------------------------- sightings
    def _apply(self, s: Sighting) -> None:
        """Initialise or update landmark ``s.landmark`` in every particle; weight on re-sight."""
        nz, m, j, k = self.noise, self.m, s.landmark, s.step
        h = self._head[:, k]
        z = self._traj[:, k] + _rotate(s.rel, h)
        phi_obs = h + s.rel_phi
        r, r_phi = s.rel_sd**2, (nz.sight_phi_sd * DEG) ** 2
        wl = s.wl + self.rng.normal(0.0, s.wall_sd[0], m)
        wr = s.wr + self.rng.normal(0.0, s.wall_sd[1], m)
        rl, rr = s.wall_sd[0] ** 2, s.wall_sd[1] ** 2
        if not self.known[j]:
            self.mu[:, j], self.var[j] = z, r
            self.phi[:, j], self.phi_var[j] = phi_obs, r_phi
            self.wl[:, j], self.wr[:, j] = wl, wr
            self.wl_var[j], self.wr_var[j] = rl, rr
            self.known[j] = True
            return
        sp = self.var[j] + r
        innov = z - self.mu[:, j]
        ll = -0.5 * (innov**2).sum(axis=1) / (sp + nz.pf_lik_pos_sd**2)
        self.mu[:, j] += (self.var[j] / sp) * innov
        self.var[j] *= r / sp
        raw = phi_obs - self.phi[:, j]
        dphi = wrap_half_pi(raw)
        flipped = np.round((raw - dphi) / np.pi).astype(int) % 2 == 1
        sphi = self.phi_var[j] + r_phi
        ll += -0.5 * dphi**2 / (sphi + (nz.pf_lik_phi_sd * DEG) ** 2)
        self.phi[:, j] += (self.phi_var[j] / sphi) * dphi
        self.phi_var[j] *= r_phi / sphi
        wl, wr = np.where(flipped, wr, wl), np.where(flipped, wl, wr)
        self.wl[:, j] += self.wl_var[j] / (self.wl_var[j] + rl) * (wl - self.wl[:, j])
        self.wr[:, j] += self.wr_var[j] / (self.wr_var[j] + rr) * (wr - self.wr[:, j])
        self.wl_var[j] *= rl / (self.wl_var[j] + rl)
        self.wr_var[j] *= rr / (self.wr_var[j] + rr)
        self.logw += ll

    def weights(self) -> np.ndarray:
        """Normalised particle weights."""
        w = np.exp(self.logw - self.logw.max())
        return w / w.sum()

    def _maybe_resample(self) -> None:
        """Systematic resampling when the effective sample size is below the threshold."""
        w = self.weights()
        if 1.0 / float(np.sum(w**2)) >= self.noise.pf_ess_fraction * self.m:
            return
        u = (self.rng.random() + np.arange(self.m)) / self.m
        idx = np.minimum(np.searchsorted(np.cumsum(w), u), self.m - 1)
        for name in ("mu", "phi", "wl", "wr", "_traj", "_head", "_scale", "_bias"):
            setattr(self, name, getattr(self, name)[idx])
        self._roughen(np.concatenate([[False], idx[1:] == idx[:-1]]))
        self.logw = np.zeros(self.m)
        self._events.append(idx)
        self.resamples += 1

    def _roughen(self, dup: np.ndarray) -> None:
        """Redraw duplicated particles' landmarks from their own Gaussian posteriors.

        Without this, repeated resampling leaves every landmark with a handful of distinct
        samples; with it, copies spread by the landmark's remaining uncertainty.
        """
        f, n = self.noise.pf_roughen, int(dup.sum())
        if f <= 0 or n == 0:
            return
        known = self.known
        sd = f * np.sqrt(self.var * known)
        self.mu[dup] += self.rng.normal(0.0, 1.0, (n, len(known), 2)) * sd[None, :, None]
        self.phi[dup] += self.rng.normal(0.0, 1.0, (n, len(known))) * (
            f * np.sqrt(self.phi_var * known)
        )

    # --------------------------------------------------------------- results
    def best(self) -> int:
        """Index of the highest-weight particle."""
        return int(np.argmax(self.logw))

    def best_trajectories(self) -> list[np.ndarray]:
        """Each walk's trajectory as the best particle (and its ancestors) walked it.

        A loop walk takes the best-closing particle's shape, started from the best
        particle's own start pose.
        """
        idx = self.best()
        out: list[np.ndarray] = []
        walks = zip(self.trajectories, self.headings0, self.shape_of, self.ancestry)
        for traj, head0, shape, events in reversed(list(walks)):
            path = traj[idx].astype(float)
            if shape is not None:
                local = traj[shape].astype(float) - traj[shape, 0]
                turn = np.full(len(local), head0[idx] - head0[shape])
                path = path[0] + _rotate_each(local, turn)
            out.append(path)
            for e in reversed(events):
                idx = int(e[idx])
        return out[::-1]

    def samples(self) -> dict[str, np.ndarray]:
        """Per-landmark samples: arrays (M, N) of x, y, phi in [0, pi), wl, wr and weight."""
        turns = np.floor(self.phi / np.pi)
        flip = turns.astype(int) % 2 == 1
        wl = np.clip(np.where(flip, self.wr, self.wl), 0.0, None)
        wr = np.clip(np.where(flip, self.wl, self.wr), 0.0, None)
        w = np.broadcast_to(self.weights()[:, None], self.phi.shape)
        return {
            "x": self.mu[..., 0],
            "y": self.mu[..., 1],
            "phi": self.phi - turns * np.pi,
            "wl": wl,
            "wr": wr,
            "weight": w,
        }
