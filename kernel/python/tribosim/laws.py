"""Wear and friction laws written in Python, registered with tribosim.register_plugin: examples
of the plugin interface and references for laws of one's own (docs/python.md).

    import tribosim
    from tribosim.laws import ArchardWear
    tribosim.register_plugin("wear.py_archard", ArchardWear)
"""
import numpy as np

from ._plugins import body, number

# Molar gas constant, J/(mol K) (CODATA 2018, exact).
GAS_CONSTANT = 8.314462618


class _WearShares:
    """The split of the worn volume over the bodies and a moving body's spreading along its
    track, as numerics::wear_shares / add_wear of the SDK (Paper C eq. 26)."""

    def configure_shares(self, params, scene):
        names = [b.name for b in scene.bodies]
        worn = params["body"]
        if worn not in names:
            raise ValueError(f"body '{worn}' is not a body of the scene ({', '.join(names)})")
        split = params["split"]
        self.shares = []
        for b in scene.bodies:
            fraction = split if b.name == worn else 1.0 - split
            if fraction > 0.0:
                self.shares.append((f"wear_depth.{b.name}", fraction, b.speed != 0.0))
        self.grid = scene.grid
        self.track_length = params["track_length"] or self.grid.nx * self.grid.dx

    def add_wear(self, ctx, local, scale):
        """Adds scale * local (m) to every share's depth; returns the largest depth."""
        max_depth = 0.0
        for field, fraction, moving in self.shares:
            depth = ctx.output(field)  # the depth at the start of the increment
            if moving:  # uniform along x: each grid line's volume conserved
                line = local.sum(axis=0) * self.grid.dx
                depth += (fraction * scale) / self.track_length * line
            else:
                depth += (fraction * scale) * local
            max_depth = max(max_depth, float(depth.max()))
        return max_depth


_SHARE_SCHEMA = [
    body("body", "body that receives the fraction `split` of the wear"),
    number("split", "1", "fraction of the worn volume given to `body`; the rest goes to the other body", 1.0,
           minimum=0.0, maximum=1.0),
    number("track_length", "m", "track length over which a moving body's wear is spread (0: grid length)", 0.0,
           minimum=0.0),
]


class ArchardWear(_WearShares):
    """Local Archard wear dh = k p dS (Paper C eq. 26), the same law as wear.archard."""

    schema = [number("coefficient", "m^2/N", "specific wear rate k, m^3 per N of load and m of sliding", 0.0,
                     minimum=0.0)] + _SHARE_SCHEMA

    def configure(self, params, scene):
        self.k = params["coefficient"]
        self.configure_shares(params, scene)

    def io(self):
        return {"reads": ["pressure"], "accumulates": [field for field, _, _ in self.shares]}

    def run(self, ctx):
        pressure = ctx.field("pressure")
        sliding = ctx.sliding_increment
        max_depth = 0.0
        for field, fraction, moving in self.shares:
            depth = ctx.output(field)
            if moving:
                depth += (fraction * self.k * sliding) / self.track_length * (pressure.sum(axis=0) * self.grid.dx)
            else:
                depth += (fraction * self.k * sliding) * pressure
            max_depth = max(max_depth, float(depth.max()))
        rate = self.k * float(pressure.sum()) * self.grid.cell_area  # dW/dS = k F (eq. 25)
        ctx.set_scalar("wear_volume", ctx.scalar_at_increment_start("wear_volume") + rate * sliding)
        ctx.set_scalar("max_wear_depth", max_depth)
        ctx.set_scalar("wear_rate", rate)


class ArrheniusWear(_WearShares):
    """Archard wear with a thermally activated coefficient on the local flash temperature:
    dh = k(T) p dS, k(T) = k0 exp(-Ea / (R T)), T the surface temperature of `temperature_body`."""

    schema = [
        number("k0", "m^2/N", "pre-exponential wear coefficient k0", minimum=0.0),
        number("activation_energy", "J/mol", "activation energy Ea (0: k = k0, Archard)", 0.0, minimum=0.0),
        body("temperature_body", "body whose surface temperature activates the wear"),
    ] + _SHARE_SCHEMA

    def configure(self, params, scene):
        self.k0 = params["k0"]
        self.activation_energy = params["activation_energy"]
        self.temperature = "temperature." + params["temperature_body"]
        self.configure_shares(params, scene)
        self.local = np.zeros(scene.grid.shape)  # k(T) p, reused every call

    def io(self):
        return {"reads": ["pressure", self.temperature], "accumulates": [field for field, _, _ in self.shares]}

    def run(self, ctx):
        pressure = ctx.field("pressure")
        temperature = ctx.field(self.temperature)
        np.multiply(self.k0, np.exp(-self.activation_energy / (GAS_CONSTANT * temperature)), out=self.local)
        self.local *= pressure
        sliding = ctx.sliding_increment
        max_depth = self.add_wear(ctx, self.local, sliding)
        rate = float(self.local.sum()) * self.grid.cell_area  # dW/dS, m^3/m
        ctx.set_scalar("wear_volume", ctx.scalar_at_increment_start("wear_volume") + rate * sliding)
        ctx.set_scalar("max_wear_depth", max_depth)
        ctx.set_scalar("wear_rate", rate)


class ThermalSwitchFriction:
    """Friction that drops where the boundary layer desorbs (Paper D): mu = mu_low where the
    surface temperature of `body` exceeds the critical temperature, mu_high elsewhere."""

    schema = [
        number("mu_high", "1", "friction coefficient below the critical temperature", 0.1, minimum=0.0),
        number("mu_low", "1", "friction coefficient above the critical temperature", 0.05, minimum=0.0),
        number("critical_temperature", "K", "temperature at which the boundary layer fails", minimum=0.0,
               exclusive_minimum=True),
        body("body", "body whose surface temperature switches the friction"),
    ]

    def configure(self, params, scene):
        self.mu_high, self.mu_low = params["mu_high"], params["mu_low"]
        self.critical = params["critical_temperature"]
        self.temperature = "temperature." + params["body"]

    def io(self):
        # lagged: the temperature of the previous increment, unless a coupled group iterates it
        return {"optional_reads": [self.temperature], "writes": ["friction_coefficient"]}

    def run(self, ctx):
        mu = ctx.output("friction_coefficient")
        if ctx.has_field(self.temperature):
            mu[...] = np.where(ctx.field(self.temperature) > self.critical, self.mu_low, self.mu_high)
        else:
            mu[...] = self.mu_high
        ctx.set_scalar("mean_friction", float(mu.mean()))
