# Every figure a job's summary (summary.parquet) can hold, defined once: its units, how it is
# computed, and the missions / tasks it means something for.  Read by auglab.metrics_catalog
# (metric, applies, check_summary); the documentation's metrics page is generated from it.
#
# units: "text", "bool", "count" (an integer number of things), "1" (a dimensionless ratio) or a
#   physical unit; a key ending in a unit suffix (_m, _s, _deg, _J, _W, _m_s, _kg, ...) carries
#   that unit (tests/test_metrics_catalog.py checks it).
# applies_to: the kinds of job the figure means something for: the mission kinds (sawtooth,
#   spiral, rollturn, waypoint, replay) and the other tasks (stability, calibrate, ensemble).
# A name with {placeholders} stands for every name its `values` give.
kinds: [sawtooth, spiral, rollturn, waypoint, replay, stability, calibrate, ensemble]

# The kinds of each list below (YAML anchors, used by the entries' applies_to).
groups:
  all: &all [sawtooth, spiral, rollturn, waypoint, replay, stability, calibrate, ensemble]
  flown: &flown [sawtooth, spiral, rollturn, waypoint]     # missions flown by the model
  yoyo: &yoyo [sawtooth, waypoint]                          # missions that dive and climb
  turning: &turning [spiral, rollturn]                      # a held turn, measured when steady
  flight_data: &flight_data [replay, calibrate]             # jobs on logged flight data

# The handful of figures the sweep report (report.md) shows for each kind, in this order.
headline:
  sawtooth: [depth_max_m, glide_angle_dive_deg, pitch_settling_time_max_s, energy_per_km_J, range_km, endurance_days]
  spiral: [measured_radius_m, measured_yaw_rate_deg_s, measured_roll_deg, relerr_radius, endurance_days]
  rollturn: [measured_radius_m, measured_yaw_rate_deg_s, measured_roll_deg, relerr_radius, endurance_days]
  waypoint: [waypoints_reached, path_length_m, cross_track_rms_m, energy_per_km_J, range_km, endurance_days]
  replay: [replayed_rows, w_rms_cm_s, pitch_rms_deg, depth_rms_m]
  stability: [verdict, slowest_mode, slowest_pole_re, stability_lost_deg, lqr_settling_time_s, pid_settling_time_s]
  calibrate: [converged, w_rms_cm_s_6dof_held_out, w_rms_cm_s_uncalibrated_held_out, pitch_rms_deg_6dof_held_out]
  ensemble: [members, members_ok, members_stopped, members_diverged, members_failed, members_per_s]

sections:
  - title: Every job
    source: auglab.runner.job.run_job, auglab.runner.sweep.collect_sweep
    metrics:
      job:
        units: text
        definition: The job's name, its directory name - the overrides as key=value joined with commas (`run` for a single run without overrides).
        applies_to: *all
      task:
        units: text
        definition: The task the job ran (the config's `task`, `mission` for a mission).
        applies_to: *all
      glider:
        units: text
        definition: The glider's name (the `name` in its YAML file, also for a glider given as a path).
        applies_to: *all
      status:
        units: text
        definition: "`ok` when the job did what its config asks; `stopped: <why>` for a physical stop before it (seabed, grid exit, end of the current's time span, time limit, altimeter, broached); `failed` (an error); `diverged` (the state left its physical bounds); `interrupted` (Ctrl-C, SIGTERM, a sweep stopped)."
        applies_to: *all
      message:
        units: text
        definition: Why a job is not ok - the error's type and text, or the bound the state crossed; empty for an ok job.
        applies_to: *all
      warnings:
        units: text
        definition: A JSON list of what a reader of the summary should know (e.g. a spiral that ended before its steady part, a waypoint not reached, the reason of a stop).
        applies_to: *all
      wall_time_s:
        units: s
        definition: Wall-clock time of run_job, from its start to the written summary (the pictures, drawn afterwards, are not counted).
        applies_to: *all
      sim_time_s:
        units: s
        definition: Simulated time - a mission's duration_s; for the stability task the comparison's duration times the number of controllers compared; NaN for the jobs on flight data.
        applies_to: *all
      rerun_reason:
        units: text
        definition: Why a job of a resumed sweep ran again (its previous result missing, incomplete or for another config); absent when it ran for the first time.
        applies_to: *all
      viz_error:
        units: text
        definition: The error of the job's pictures, drawn after its data were written (the data are complete; only the pictures failed).
        applies_to: *all
      traceback:
        units: text
        definition: The last frames of a failed job's Python traceback.
        applies_to: *all
      resumed:
        units: bool
        definition: True in the row a resumed job returns when its complete earlier result was taken instead of running it (not written to summary.parquet).
        applies_to: *all
      job_dir:
        units: text
        definition: The job's directory inside the sweep directory (the sweep's summary.parquet only).
        applies_to: *all

  - title: Every flown mission
    source: auglab.missions.runners, auglab.missions.stream.RunStats
    metrics:
      mission:
        units: text
        definition: The mission kind flown (the config's mission.kind).
        applies_to: *flown
      end_reason:
        units: text
        definition: Why the flight ended - e.g. "4 legs completed", "duration 2000 s reached", "last waypoint reached", or the physical stop (seabed, broached, time limit, ...).
        applies_to: *flown
      duration_s:
        units: s
        definition: Simulated time from the start (t = 0) to the last output sample.
        applies_to: *flown
      depth_min_m:
        units: m
        definition: Shallowest depth z of the output samples (z positive down; negative above the surface).
        applies_to: *yoyo
      depth_max_m:
        units: m
        definition: Deepest depth z of the output samples.
        applies_to: *flown
      mean_horizontal_speed_m_s:
        units: m/s
        definition: Mean over the output samples of the horizontal speed through the water, hypot(x_dot, y_dot) (R v; in a current the ground speed differs).
        applies_to: *yoyo
      heading_error_rms_deg:
        units: deg
        definition: RMS of the heading error psi_ref - psi (wrapped to (-180, 180] deg) over the samples with a heading set-point in force (a heading controller or waypoint guidance; absent otherwise).
        applies_to: *yoyo
      heading_error_final_deg:
        units: deg
        definition: The heading error psi_ref - psi at the last sample with a heading set-point.
        applies_to: *yoyo
      heading_error_max_abs_deg:
        units: deg
        definition: Largest |psi_ref - psi| over the samples with a heading set-point.
        applies_to: *yoyo
      controller_samples:
        units: count
        definition: Controller ticks of the run (measure, guidance, command), one every controller period.
        applies_to: *flown
      input_segments:
        units: count
        definition: Piecewise-constant input segments integrated (the actuator profiles between controller ticks; each restarts the integrator).
        applies_to: *flown
      solver_steps:
        units: count
        definition: Accepted steps of the Dormand-Prince 5(4) integrator over the run.
        applies_to: *flown
      saturations:
        units: count
        definition: Events of kind `saturation` - a command or a controller output reaching its limit (rising edges).
        applies_to: *flown
      energy_unavailable:
        units: text
        definition: Why the energy figures are missing (a glider without an energy section, e.g. one built from a mapping); absent when they are computed.
        applies_to: *flown

  - title: Sawtooth (yo-yo)
    source: auglab.missions.sawtooth.summary, auglab.missions.sawtooth.LegStats
    metrics:
      legs:
        units: count
        definition: Legs flown (half-cycles, a dive or a climb), the one the run ended in included.
        applies_to: [sawtooth]
      inflections:
        units: count
        definition: Inflection events (a depth limit or the altimeter reached, the trim of the next leg commanded).
        applies_to: [sawtooth]
      horizontal_distance_m:
        units: m
        definition: hypot(x_last - x_first, y_last - y_first) of the output samples - the same quantity as distance_made_good_m.
        applies_to: [sawtooth]
      glide_angle_dive_deg:
        units: deg
        definition: Mean over the dive legs of each leg's mean glide angle over its settled samples (after the pitch settling time); negative descending.
        applies_to: [sawtooth]
      glide_angle_climb_deg:
        units: deg
        definition: The same over the climb legs (NaN when no climb was flown).
        applies_to: [sawtooth]
      pitch_overshoot_max_deg:
        units: deg
        definition: Largest pitch excursion past the new trim pitch after an inflection, over legs 2 and later (leg 1 starts trimmed).
        applies_to: [sawtooth]
      pitch_settling_time_max_s:
        units: s
        definition: Largest pitch settling time over legs 2 and later - from the inflection to the last sample outside +-0.5 deg of the trim pitch (inf when the leg ended unsettled).
        applies_to: [sawtooth]
      pitch_settling_time_mean_s:
        units: s
        definition: Mean of the same settling times.
        applies_to: [sawtooth]
      turn_depth_error_max_m:
        units: m
        definition: Largest |turn depth - depth limit| over the legs, the turn depth being the deepest (after a dive) or shallowest (after a climb) sample of the next leg.
        applies_to: [sawtooth]
      turn_depth_deepest_m:
        units: m
        definition: Deepest of the legs' turn depths.
        applies_to: [sawtooth]
      turn_depth_shallowest_m:
        units: m
        definition: Shallowest of the legs' turn depths (an upper turn when a climb ended in an inflection, else a lower one).
        applies_to: [sawtooth]
      trim_pitch_dive_deg:
        units: deg
        definition: Pitch of the steady-glide trim of the first dive leg (steady_glide at -glide_angle_deg; in a stratified ocean at the leg's mid-depth).
        applies_to: [sawtooth]
      trim_pitch_climb_deg:
        units: deg
        definition: Pitch of the steady-glide trim of the first climb leg.
        applies_to: [sawtooth]
      trim_rp1_dive_m:
        units: m
        definition: Moving-mass position r_p1 of the first dive leg's trim.
        applies_to: [sawtooth]
      trim_mb_dive_kg:
        units: kg
        definition: Ballast mass m_b of the first dive leg's trim.
        applies_to: [sawtooth]

  - title: Spiral and roll-turn
    source: auglab.missions.spiral.summary, auglab.missions.spiral.SpiralStats
    metrics:
      measured_roll_deg:
        units: deg
        definition: Mean roll phi over the steady part (t >= steady_after_s).
        applies_to: *turning
      measured_pitch_deg:
        units: deg
        definition: Mean pitch theta over the steady part.
        applies_to: *turning
      measured_sideslip_deg:
        units: deg
        definition: Mean sideslip beta over the steady part.
        applies_to: *turning
      measured_speed_m_s:
        units: m/s
        definition: Mean speed through the water |v| over the steady part.
        applies_to: *turning
      measured_yaw_rate_deg_s:
        units: deg/s
        definition: Least-squares slope of the unwrapped heading psi over the steady part.
        applies_to: *turning
      measured_radius_m:
        units: m
        definition: Radius of the algebraic least-squares circle (Kasa 1976) through the horizontal track x, y of the steady part.
        applies_to: *turning
      measured_horizontal_speed_m_s:
        units: m/s
        definition: Mean horizontal speed through the water hypot(x_dot, y_dot) over the steady part.
        applies_to: *turning
      measured_sink_rate_m_s:
        units: m/s
        definition: Mean z_dot (positive down) over the steady part.
        applies_to: *turning
      "predicted_{quantity}":
        values: {quantity: [roll_deg, pitch_deg, sideslip_deg, speed_m_s, yaw_rate_deg_s, radius_m, horizontal_speed_m_s, sink_rate_m_s]}
        units: {roll_deg: deg, pitch_deg: deg, sideslip_deg: deg, speed_m_s: m/s, yaw_rate_deg_s: deg/s, radius_m: m, horizontal_speed_m_s: m/s, sink_rate_m_s: m/s}
        definition: The {quantity} of the model's steady spiral equilibrium (steady_spiral at -glide_angle_deg, speed, rudder_deg, rp2, roll_angle_deg), to compare with measured_{quantity}.
        applies_to: *turning
      "relerr_{quantity}":
        values: {quantity: [roll, pitch, sideslip, speed, yaw_rate, radius, horizontal_speed, sink_rate]}
        units: "1"
        definition: Relative error |measured - predicted| / |predicted| of the {quantity} (NaN when the prediction is 0).
        applies_to: *turning
      circle_center_x_m:
        units: m
        definition: x of the fitted circle's centre.
        applies_to: *turning
      circle_center_y_m:
        units: m
        definition: y of the fitted circle's centre.
        applies_to: *turning
      circle_fit_rms_m:
        units: m
        definition: RMS radial residual of the circle fit, sqrt(mean((|p - c| - r)^2)) over the steady samples.
        applies_to: *turning
      turns:
        units: "1"
        definition: Turns flown in the steady part, |psi_last - psi_first| / 2 pi of the unwrapped heading.
        applies_to: *turning
      steady_samples:
        units: count
        definition: Output samples of the steady part (t >= steady_after_s); 0 when there were fewer than 10 (the run ended first) and the measured figures are NaN.
        applies_to: *turning
      steady_after_s:
        units: s
        definition: Start of the steady part - the config's mission.steady_after.
        applies_to: *turning
      roll_std_deg:
        units: deg
        definition: Sample standard deviation (ddof 1) of the roll over the steady part.
        applies_to: *turning
      pitch_std_deg:
        units: deg
        definition: Sample standard deviation (ddof 1) of the pitch over the steady part.
        applies_to: *turning

  - title: Waypoint route
    source: auglab.missions.waypoint.tables_and_summary, auglab.missions.waypoint.Navigator
    metrics:
      waypoints:
        units: count
        definition: Waypoints of the route.
        applies_to: [waypoint]
      waypoints_reached:
        units: count
        definition: Waypoints reached (horizontal distance below arrival_radius), in order.
        applies_to: [waypoint]
      all_reached:
        units: bool
        definition: Every waypoint was reached.
        applies_to: [waypoint]
      path_length_m:
        units: m
        definition: Horizontal length of the ground track, the sum of hypot(dx, dy) between consecutive output samples.
        applies_to: [waypoint]
      route_length_m:
        units: m
        definition: Length of the planned route, the polyline from the start through every waypoint.
        applies_to: [waypoint]
      route_completed_m:
        units: m
        definition: Length of the planned route up to the last waypoint reached.
        applies_to: [waypoint]
      cross_track_mean_abs_m:
        units: m
        definition: Mean |cross-track error| - the distance of the ground position from the route segment (previous waypoint or the start -> the target) - over the samples flying toward a waypoint.
        applies_to: [waypoint]
      cross_track_rms_m:
        units: m
        definition: RMS of the cross-track error over the same samples.
        applies_to: [waypoint]
      cross_track_max_abs_m:
        units: m
        definition: Largest |cross-track error| over the same samples.
        applies_to: [waypoint]
      arrival_distance_max_m:
        units: m
        definition: Largest true horizontal distance from a waypoint at its arrival (the arrival is judged on the glider's own position estimate when it navigates by dead reckoning).
        applies_to: [waypoint]
      surfacings:
        units: count
        definition: GPS fixes at the upper inflections (dead-reckoning navigation - in a current or with current_correction; absent otherwise).
        applies_to: [waypoint]
      surfacing_offset_mean_m:
        units: m
        definition: Mean distance between the GPS fix and the glider's own position estimate at the surfacings.
        applies_to: [waypoint]
      surfacing_offset_max_m:
        units: m
        definition: Largest such distance.
        applies_to: [waypoint]
      surfacing_offset_last_m:
        units: m
        definition: That distance at the last surfacing.
        applies_to: [waypoint]
      dac_estimate_x_m_s:
        units: m/s
        definition: x component of the last depth-averaged current estimate, (GPS fix - dead-reckoned position) / time under water (Eriksen et al. 2001).
        applies_to: [waypoint]
      dac_estimate_y_m_s:
        units: m/s
        definition: y component of the same estimate.
        applies_to: [waypoint]
      current_correction:
        units: bool
        definition: The glider corrected its dead reckoning and heading with the current estimate (the config's mission.current_correction).
        applies_to: [waypoint]

  - title: Energy and endurance
    source: auglab.energy.EnergyAccumulator
    metrics:
      energy_total_J:
        units: J
        definition: energy_pump_J + energy_moving_mass_J + energy_rudder_J + energy_hotel_J.
        applies_to: *flown
      energy_pump_J:
        units: J
        definition: Buoyancy-pump energy, the sum over the samples where the ballast mass falls of (p + pump_pressure_offset_pa) dV / pump_efficiency, with dV = -dm_b / rho(z) and p the sea pressure (gsw) at the mid-sample depth.
        applies_to: *flown
      energy_moving_mass_J:
        units: J
        definition: Moving-mass energy over r_p1 and r_p2, the sum of the positive mechanical work max(F dr_p, 0) / moving_mass_efficiency plus moving_mass_energy_per_m |dr_p|, with F = m_bar (w_p - g_b).
        applies_to: *flown
      energy_rudder_J:
        units: J
        definition: rudder_energy_per_rad times the total rudder travel, the sum of |d delta|.
        applies_to: *flown
      energy_hotel_J:
        units: J
        definition: hotel_power_w times duration_s.
        applies_to: *flown
      pumped_volume_m3:
        units: m^3
        definition: Buoyancy volume pumped out, the sum of dV over the pumping samples.
        applies_to: *yoyo
      pump_depth_mean_m:
        units: m
        definition: Mean pumping depth, weighted by the volume pumped (NaN when nothing was pumped).
        applies_to: *yoyo
      dives:
        units: count
        definition: Dives of the depth record - deep turning points at least dive_min_prominence_m below the shallower turning points around them (a run ending at its deepest point counts its dive).
        applies_to: *yoyo
      energy_per_dive_J:
        units: J
        definition: energy_total_J / dives.
        applies_to: *yoyo
      pump_energy_per_dive_J:
        units: J
        definition: energy_pump_J / dives.
        applies_to: *yoyo
      distance_made_good_m:
        units: m
        definition: Horizontal distance from the start to the end position, hypot(x_last - x_first, y_last - y_first) over ground.
        applies_to: *yoyo
      energy_per_km_J:
        units: J/km
        definition: energy_total_J / (path length flown through the water [km]), the path length being the sum of hypot(x_dot, y_dot) dt over the run (in still water, the ground track's length).
        applies_to: *yoyo
      mean_power_W:
        units: W
        definition: energy_total_J / duration_s.
        applies_to: *flown
      battery_usable_J:
        units: J
        definition: battery_capacity_wh x 3600 x (1 - battery_reserve_fraction) - the glider's battery less the reserve kept for recovery.
        applies_to: *flown
      endurance_days:
        units: d
        definition: battery_usable_J / mean_power_W, in days - how long the usable battery lasts flying this mission.
        applies_to: *flown
      range_km:
        units: km
        definition: battery_usable_J / energy_per_km_J - the distance through the water the usable battery carries the glider at this mission's energy per km.
        applies_to: *yoyo
      dives_per_battery:
        units: "1"
        definition: battery_usable_J / energy_per_dive_J - the dives of this mission the usable battery pays for.
        applies_to: *yoyo

  - title: Stability analysis (task=stability)
    source: auglab.analysis.task.run_stability_task
    metrics:
      verdict:
        units: text
        definition: "Of the linearisation at the nominal glide (stability.nominal, actuators held): `stable` (every pole Re < -1e-7 1/s), `unstable` (some Re > 1e-7 1/s) or `marginal`."
        applies_to: [stability]
      n_states:
        units: count
        definition: States of the reduced linear model (the states that do not change the dynamics dropped).
        applies_to: [stability]
      dropped_states:
        units: text
        definition: The states left out of the reduced model, comma-separated.
        applies_to: [stability]
      slowest_pole_re:
        units: 1/s
        definition: Real part of the least-damped pole (the largest real part) of the nominal glide.
        applies_to: [stability]
      slowest_pole_im:
        units: 1/s
        definition: "|Imaginary part| of that pole (0 for a real pole)."
        applies_to: [stability]
      slowest_mode:
        units: text
        definition: The mode label of that pole (surge, heave-pitch, spiral, dutch-roll-like, ...).
        applies_to: [stability]
      planar_controllable:
        units: bool
        definition: The planar (vertical-plane) subsystem is controllable from its inputs (rank of the scaled controllability matrix).
        applies_to: [stability]
      planar_observable_depth_pitch_speed:
        units: bool
        definition: The planar subsystem is observable from depth, pitch and speed.
        applies_to: [stability]
      atlas_points:
        units: count
        definition: Points of the glide atlas (glide angles x speeds).
        applies_to: [stability]
      atlas_unstable_points:
        units: count
        definition: Glide-atlas points with at least one pole of positive real part.
        applies_to: [stability]
      atlas_max_re:
        units: 1/s
        definition: Largest pole real part over the glide atlas.
        applies_to: [stability]
      stability_lost_deg:
        units: deg
        definition: "JSON {speed [m/s]: [glide angles]} - where the largest pole real part crosses zero along the glide-angle axis, located by root finding bracketed by the atlas grid."
        applies_to: [stability]
      stability_lost_modes:
        units: text
        definition: "JSON {speed [m/s]: [modes]} - the mode that crosses at each of those angles."
        applies_to: [stability]
      spiral_points:
        units: count
        definition: Converged steady spirals of the spiral atlas (rudder_deg x rp2).
        applies_to: [stability]
      spiral_unstable_points:
        units: count
        definition: Spiral-atlas equilibria with at least one pole of positive real part.
        applies_to: [stability]
      lqr_settling_time_s:
        units: s
        definition: After a pitch disturbance of stability.comparison.pitch_disturbance_deg from the nominal glide, with the LQR controller - the last time |theta - theta_trim| exceeds band_deg (inf when still outside at the end).
        applies_to: [stability]
      pid_settling_time_s:
        units: s
        definition: The same with the PID pitch controller.
        applies_to: [stability]
      lqr_overshoot_pct:
        units: "%"
        definition: With the LQR controller, the largest pitch excursion past the trim on the side opposite the initial deviation, in % of the initial deviation.
        applies_to: [stability]
      pid_overshoot_pct:
        units: "%"
        definition: The same with the PID pitch controller.
        applies_to: [stability]

  - title: Flight data (task=calibrate, mission=replay)
    source: auglab.calibration_task.run_calibration_task, auglab.calibration_task.run_replay_task
    metrics:
      files:
        units: text
        definition: The flight files read, comma-separated.
        applies_to: *flight_data
      mask:
        units: text
        definition: The rows fitted, in words (yo's, phases, depths, times, the seconds left out around the surface).
        applies_to: [calibrate]
      time_range:
        units: text
        definition: UTC time range of the fitted rows.
        applies_to: [calibrate]
      fitted_rows:
        units: count
        definition: Rows of the flight record the coefficients were fitted on.
        applies_to: [calibrate]
      held_out_rows:
        units: count
        definition: Rows held out and predicted with the fitted glider (calibration.validate).
        applies_to: [calibrate]
      nfev:
        units: count
        definition: Least-squares evaluations of the 6-DOF fit (each one replays the fitted dives).
        applies_to: [calibrate]
      converged:
        units: bool
        definition: The least-squares fit met its tolerances (xtol, ftol) within max_nfev.
        applies_to: [calibrate]
      "w_rms_cm_s_{model}_{rows}":
        values: {model: [uncalibrated, 6dof, steady], rows: [fitted, held_out, held_out_at_depth]}
        units: cm/s
        definition: RMS of the vertical-velocity residual w_model - w_observed over the {rows} rows (fitted - the calibration's mask; held_out - the rows predicted; held_out_at_depth - the rows predicted within the mask's min_depth / max_depth, scored like the fitted ones), for the {model} glider (uncalibrated - as loaded; 6dof - the 6-DOF fit; steady - the steady-state fit).
        applies_to: [calibrate]
      "pitch_rms_deg_{model}_{rows}":
        values: {model: [uncalibrated, 6dof], rows: [fitted, held_out, held_out_at_depth]}
        units: deg
        definition: RMS of the pitch residual pitch_model - pitch_observed over the {rows} rows, for the {model} glider (the steady-state model takes the measured pitch as input, so it has none).
        applies_to: [calibrate]
      "fit_{parameter}":
        values: {parameter: [volume_offset, K_D0, K_D, K_L, K_M, K_q2, rp3, rb1, rp2, rp1_offset, J2, compressibility, thermal_expansion, battpos_delay, pumped_delay]}
        units: {volume_offset: "m^3", K_D0: kg/m, K_D: kg/m/rad^2, K_L: kg/m/rad, K_M: kg/rad, K_q2: kg s/rad, rp3: m, rb1: m, rp2: m, rp1_offset: m, J2: kg m^2, compressibility: 1/dbar, thermal_expansion: 1/degC, battpos_delay: s, pumped_delay: s}
        definition: The fitted value of the 6-DOF model's coefficient {parameter} (auglab.calibration.FIT_PARAMETERS and DELAY_PARAMETERS; only the coefficients of calibration.fit appear).
        applies_to: [calibrate]
      "fit_{parameter}_std":
        values: {parameter: [volume_offset, K_D0, K_D, K_L, K_M, K_q2, rp3, rb1, rp2, rp1_offset, J2, compressibility, thermal_expansion, battpos_delay, pumped_delay]}
        units: {volume_offset: "m^3", K_D0: kg/m, K_D: kg/m/rad^2, K_L: kg/m/rad, K_M: kg/rad, K_q2: kg s/rad, rp3: m, rb1: m, rp2: m, rp1_offset: m, J2: kg m^2, compressibility: 1/dbar, thermal_expansion: 1/degC, battpos_delay: s, pumped_delay: s}
        definition: Standard error of the fitted {parameter}, from the least-squares Jacobian.
        applies_to: [calibrate]
      rows:
        units: text
        definition: The rows replayed, in words (mission.mask, else the calibration's mask).
        applies_to: [replay]
      replayed_rows:
        units: count
        definition: Rows of the flight record replayed through the model.
        applies_to: [replay]
      w_rms_cm_s:
        units: cm/s
        definition: RMS of the vertical-velocity residual w_model - w_observed over the replayed rows.
        applies_to: [replay]
      pitch_rms_deg:
        units: deg
        definition: RMS of the pitch residual over the replayed rows.
        applies_to: [replay]
      depth_rms_m:
        units: m
        definition: RMS of the depth residual over the replayed rows.
        applies_to: [replay]

  - title: Ensembles (task=ensemble)
    source: auglab.ensemble.run.ensemble_task (each member's row is in the job's members.parquet)
    metrics:
      members:
        units: count
        definition: Members of the ensemble (the rows of its table, or ensemble.n of its design).
        applies_to: [ensemble]
      "members_{category}":
        values: {category: [ok, stopped, diverged, failed, interrupted]}
        units: count
        definition: "Members whose status is {category} (`stopped` - any `stopped: <why>`) in members.parquet."
        applies_to: [ensemble]
      members_reused:
        units: count
        definition: Members of a resumed ensemble taken from its earlier run (their record, key and time series verified) instead of run again.
        applies_to: [ensemble]
      members_run:
        units: count
        definition: Members run by this job (members less members_reused).
        applies_to: [ensemble]
      members_per_s:
        units: 1/s
        definition: Members run per second of the job's wall-clock time (NaN when none ran).
        applies_to: [ensemble]
      workers:
        units: count
        definition: Worker processes that ran the members' batches.
        applies_to: [ensemble]
      batches:
        units: count
        definition: Batches the members were run in (each a worker's unit of work).
        applies_to: [ensemble]
