"""The area-light sampling strategies that the tools in tools/area compare,
and the scene keys each one sets on light N, in one place so that every
tool renders a strategy the same way.

`analytic` is the fixed budget (the adaptive estimator off), `adaptive` the
default analytic light and `adaptive-unbiased` its unbiased variant; any
other name is a value of lights.N.sampling (adaptive applies to analytic
only).
"""

# The strategies that are analytic with lights.N.adaptive set, and its value.
ADAPTIVE = {"adaptive": True, "adaptive-unbiased": "unbiased"}


def strategy_sets(light, strategy, adaptive_known=True):
    """[(key, value)] for light `light` rendered with `strategy`, values as
    Python (JSON) values. adaptive_known=False is for a build without the
    adaptive estimator, which refuses the `adaptive` key: its analytic is
    the plain one and it has neither adaptive strategy."""
    sampling = (f"lights.{light}.sampling", "analytic" if strategy in ADAPTIVE else strategy)
    if strategy in ADAPTIVE:
        if not adaptive_known:
            raise ValueError(f"{strategy}: this build has no adaptive estimator")
        return [sampling, (f"lights.{light}.adaptive", ADAPTIVE[strategy])]
    if strategy == "analytic" and adaptive_known:
        return [sampling, (f"lights.{light}.adaptive", False)]
    return [sampling]
