# Calibration task (python -m auglab task=calibrate data=[files] glider=...): fit a glider's
# coefficients to its own dives, then predict the dives it was not fitted on
# (auglab.calibration_task.run_calibration_task).  The same keys drive mission=replay
# (auglab.calibration_task.run_replay_task: the glider replayed on the data, no fit).
data: []                     # flight files: Slocum .dbd + .ebd (or .sbd/.tbd ...) of one glider, or one
                             # OG1 / IOOS glider .nc file; "sample:amadeus" / "sample:sebastian" are the
                             # sample dives (dbdreader 0.6.3's data, fetched into the user cache)
read:                        # auglab.read_flight_data options
  cache_dir: null            # Slocum header-cache folder (null: a cac/ folder beside the files)
  engine: null               # xarray engine for NetCDF files (null: netcdf4)
  surface_depth: 1.0         # rows shallower than this [m] ...
  surface_duration: 60.0     # ... for at least this long [s] are surface rows (yo 0)
  min_excursion: 3.0         # smallest depth reversal that counts as a turn [m]
fit: [volume_offset, K_D0, K_D, K_L, rp3, rb1, compressibility, rp1_offset, J2, K_q2, battpos_delay, pumped_delay]
                             # 6-DOF coefficients (auglab.calibration.FIT_PARAMETERS: also K_M, rp2,
                             # thermal_expansion); volume_offset [m^3], K_* [kg/m...], rp3/rb1/rp1_offset [m],
                             # J2 [kg m^2] (pitch inertia with added inertia), K_q2 [kg s/rad] (pitch damping),
                             # compressibility [1/dbar]; and the replay's actuator delays battpos_delay,
                             # pumped_delay [s] (auglab.calibration.DELAY_PARAMETERS: the moving mass and the
                             # pump act as their logged values did that long before; the prediction uses them)
steady_fit: [volume_offset, K_D0, K_D, compressibility]
                             # steady-state model (measured pitch as input); [] skips it
mask:                        # the rows fitted (auglab.calibration.row_mask; null keys are ignored)
  yos: [1, 2, 3]             # yo numbers (null: every yo)
  phases: null               # [dive, climb] subset (null: both)
  min_depth: 3.0             # [m]: shallower, the hull (1.5 m, pitched 25 deg) is within a hull length and a
                             # wave height of the surface - surface and wave forces the model (a submerged
                             # body in still water) does not carry; null: every depth
  max_depth: null            # [m]
  t_min: null                # [s since the record's first sample]
  t_max: null                # [s]
  after_surface: 120.0       # leave out the first seconds after a surface stay [s] (a Slocum deflates
                             # its air bladder as it dives: buoyancy the model does not carry)
  before_surface: 30.0       # ... and the last seconds before one [s] (its surfacing manoeuvre)
validate:                    # the held-out rows replayed with the fitted glider (the prediction); the
                             # mask's after_surface / before_surface apply to them too
  yos: null                  # yo numbers (null: every yo the mask does not select)
weights:                     # residual scales of the least squares
  w_cm_s: 1.0                # vertical velocity [cm/s]
  pitch_deg: 1.0             # pitch [deg]
solver:
  max_nfev: 400              # least-squares evaluations (each one replays the masked dives)
  xtol: 1.0e-6               # step tolerance (of the coefficients in units of their typical change)
  ftol: 1.0e-6               # relative cost tolerance
  rtol: 1.0e-7               # integrator relative tolerance of the replays
  atol: 1.0e-9               # integrator absolute tolerance
