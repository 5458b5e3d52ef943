"""The rudder models of the minimum-time OCP, one object per rudder.

A :class:`~sptoc.verify.model.HeadingModel` holds its rudder in ``steering``, an instance of
:class:`~sptoc.verify.rudders.base.Rudder` (the protocol: every question on which the rudders
differ is one of its methods). The transcription (:mod:`sptoc.verify.phases`), the direct
method (:mod:`sptoc.verify.ocp`), the refinement (:mod:`sptoc.verify.multiphase`), the
certificate (:mod:`sptoc.verify.certificate`), the closed forms (:mod:`sptoc.verify.adjusting`)
and the optimum's report (:mod:`sptoc.verify.optimum`) ask it and never test which rudder it is
(but for the one input check of ``adjusting.rate_limited_band_cut``, a bound of the rate-limited
rudder only).

- :mod:`~sptoc.verify.rudders.base`: the protocol and the construction of a rudder state.
- :mod:`~sptoc.verify.rudders.ideal`: the paper's rudder, the control itself
  (:data:`~sptoc.verify.rudders.ideal.IDEAL`, every model's default).
- :mod:`~sptoc.verify.rudders.rate`: a rate-limited rudder, a state moving at most at a rate R
  (:func:`~sptoc.verify.rudders.rate.rate_limited`).
- :mod:`~sptoc.verify.rudders.lag`: the simulator's first-order servo, with or without its rate
  limit (:func:`~sptoc.verify.rudders.lag.lagged`).
"""
