"""Glider design tools: parameters from geometry and from published flight models.

* ``auglab.design.geometry`` - added masses (Lamb's k-factors for a prolate
  spheroid, strip theory for wings and fins), hull inertia, lift slopes,
  friction drag and the lateral/damping estimates of the Graver (2005) model.
* ``auglab.design.flight_models`` - conversions of published flight models
  (the Seaglider model of Eriksen et al. 2001) and of published performance
  figures (Spray, Sherman et al. 2001) into this model's coefficients.
* ``auglab.design.library`` - what a shipped/custom glider file says about
  itself beyond the loader's fields (coefficient status, nominal glide).
"""
