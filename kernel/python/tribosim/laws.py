"""Wear and friction laws written in Python, registered with tribosim.register_plugin: examples
of the plugin interface and references for laws of one's own (docs/python.md).

    import tribosim
    from tribosim.laws import ArchardWear
    tribosim.register_plugin("wear.py_archard", ArchardWear)
"""
import numpy as np

from ._plugins import body, number, string
from ._tribosim import ParameterError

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
    """The friction of a boundary layer that fails above a critical temperature (Paper D), the
    same law as friction.thermal_switch: mu = mu_high where the surface temperature exceeds the
    critical temperature (layer failed), mu_low elsewhere; mu_low before any temperature exists."""

    schema = [
        number("critical_temperature", "K", "temperature above which the boundary layer fails", minimum=0.0,
               exclusive_minimum=True),
        number("mu_low", "1", "friction coefficient where the boundary layer protects", 0.1, minimum=0.0),
        number("mu_high", "1", "friction coefficient where the boundary layer failed", 0.4, minimum=0.0),
        string("body", 'whose surface temperature decides: "both" (the maximum) or a body name', "both"),
    ]

    def configure(self, params, scene):
        self.critical = params["critical_temperature"]
        self.mu_low, self.mu_high = params["mu_low"], params["mu_high"]
        if self.mu_high < self.mu_low:
            raise ParameterError("mu_high", "must not be below mu_low (failure of the layer raises friction)")
        names = [b.name for b in scene.bodies]
        selection = params["body"]
        if selection != "both" and selection not in names:
            raise ParameterError("body", f"'{selection}' is neither \"both\" nor a body of the scene {names}")
        self.temperatures = ["temperature." + n for n in (names if selection == "both" else [selection])]

    def io(self):
        return {"optional_reads": self.temperatures + ["contact_mask", "pressure"],
                "writes": ["friction_coefficient"]}

    def run(self, ctx):
        mu = ctx.output("friction_coefficient")
        present = [ctx.field(name) for name in self.temperatures if ctx.has_field(name)]
        temperature = np.maximum.reduce(present) if present else None
        if temperature is not None:
            mu[...] = np.where(temperature > self.critical, self.mu_high, self.mu_low)
        else:
            mu[...] = self.mu_low  # first pass of a coupled group: layer intact
        mask = ctx.field("contact_mask") > 0.5 if ctx.has_field("contact_mask") else np.ones(mu.shape, bool)
        pressure = ctx.field("pressure") if ctx.has_field("pressure") else None
        if pressure is not None and pressure.sum() > 0.0:
            mean = float((mu * pressure).sum() / pressure.sum())  # load-weighted mean
        else:
            mean = float(mu[mask].mean()) if mask.any() else self.mu_low
        switched = float((temperature[mask] > self.critical).mean()) if temperature is not None and mask.any() else 0.0
        ctx.set_scalar("mean_friction", mean)
        ctx.set_scalar("switched_fraction", switched)
