# A real vehicle: Teledyne Webb Slocum G2 with the 200 m ("shallow") buoyancy pump, as flown by
# HZG's amadeus and sebastian in the German Bight (the sample dives of the dbdreader package,
# auglab.flightdata.sample_dives).  Published vehicle figures (length, hull diameter, mass, pump
# swing, fin limit), gliderflight's documented flight-model defaults (Merckelbach et al. 2019,
# J. Atmos. Oceanic Technol. 36(2) 281-296, doi:10.1175/JTECH-D-18-0168.1) converted to the
# Graver (2005) coefficients, and Graver's Slocum moments and inertias (seed Tables 4.2-4.3).
#
# gliderflight writes L = 1/2 rho S (a_w + a_h) alpha U^2 and D = 1/2 rho S (C_D0 + C_D1 alpha^2) U^2,
# so with rho = 1024 kg/m^3 (its RHO0) and S = 0.1 m^2:
#     K_L = 1/2 rho S (a_w + a_h),  K_D0 = 1/2 rho S C_D0,  K_D = 1/2 rho S C_D1,
#     a_w = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 Omega) + 4))   (AR = 7, Omega = 43 deg) = 3.7343 /rad,
#     C_D1 = a_w^2 / (pi e AR) + C_D1,hull                     (e = 0.8, C_D1,hull = 9.7) = 10.4926.
# The buoyancy pump moves sea water into and out of the nose: the model carries it as the
# ballast mass m_b at r_b (nose), so pumping changes the buoyancy AND pitches the glider;
# m_b = mass.m_b - rho_ref x (pumped volume).  The moving mass is the pitch battery pack; its
# position follows the logged battery position through the ``sensors`` section (replay).
# Units: SI (kg, m, s); hydrodynamic coefficients multiply V^2 (and angles in radians).
name: slocum_g2_shallow
description: Slocum G2 200 m glider (HZG amadeus/sebastian), vendor figures with gliderflight's flight-model defaults; uncalibrated
depth_rating: 200.0          # [m]
nominal: {glide_angle_deg: 25.0, speed: 0.3}
lateral_coefficients: estimated
rudder_coefficients: estimated
geometry:
  length: 1.5                # hull length [m]
  radius: 0.11               # hull radius [m] (22 cm diameter)
mass:
  m_h: 44.75                 # hull mass (everything but the pitch battery and the pump's water) [kg]
  m_b: 0.25                  # water in the pump's cylinder at 0 cc pumped [kg]
  m_bar: 9.0                 # pitch battery pack (moving mass) [kg]
  m_w: 0.0                   # static offset point mass [kg]
  m: 54.0                    # displaced fluid mass at rho_ref, 0 dbar, T_ref, 0 cc pumped [kg]
  m_f: [10.8, 49.68, 49.68]  # added masses [kg]
  J: [4.0, 12.0, 11.0]       # J = J_h + J_f, principal [kg m^2]
positions:
  r_p: [0.0, 0.0, 0.05]      # moving mass at battpos 0 (r_p3: its fixed vertical offset) [m]
  r_b: [0.6, 0.0, 0.0]       # where the pumped volume acts (nose) [m]
  r_w: [0.0, 0.0, 0.0]       # static offset mass [m]
hydrodynamics:
  K_L0: 0.0
  K_L: 385.7546
  K_beta: -25.825
  K_D0: 7.68
  K_D: 537.2229
  K_M0: 0.0
  K_M: -100.0
  K_MY: 100.0
  K_MR: -60.0
  K_q1: -50.188
  K_q2: -60.0
  K_q3: -55.094
rudder:
  K_D_delta: 2.0
  K_SF_delta: 5.0
  K_MY_delta: 1.0
actuators:
  rp1_range: [-0.0305, 0.0305]   # moving-mass travel, +/-1.2 in about battpos 0 [m]
  rp2_range: [-0.005, 0.005]     # no roll actuator on the G2 shallow: static lateral trim only [m]
  rp_accel_max: 0.01             # [m/s^2]
  rp_speed_max: 0.00381          # 0.15 in/s [m/s]
  mb_range: [0.01448, 0.48552]   # m_b -/+ 230 cc x rho_ref [kg]
  pump_rate: 0.044               # 43 cc/s x rho_ref [kg/s]
  rudder_max_deg: 24.6           # 0.43 rad [deg]
  rudder_rate_deg_s: 5.62        # 0.0981 rad/s [deg/s]
  rp_resolution: 1.0e-5       # moving-mass position-command resolution (deadband) [m]
  pump_resolution: 1.0e-3     # ballast-command resolution [kg] (1 cc)
  rudder_resolution_deg: 0.1  # rudder-command resolution [deg]
g: 9.81                      # [m/s^2]
# --- how the logged actuator sensors drive the model (auglab.replay; the data are in SI,
# auglab.read_flight_data: battpos [m] = m_battpos [inch] x 0.0254, pumped [m^3] = cc x 1e-6) ---
sensors:
  battpos_offset: 0.0        # r_p1 when the battery-position sensor reads 0 [m]
  battpos_scale: 1.0         # r_p1 travel per metre of logged battery travel [1]
  pumped_scale: 1.0          # displaced-volume change per m^3 of logged pumped volume [1]
  fin_scale: 1.0             # model rudder angle per radian of logged fin angle [1]
  battpos_delay_s: 0.0       # the moving mass acts as the battery position logged this long before [s]
  pumped_delay_s: 0.0        # the pump acts as the volume logged this long before [s]
# --- water and battery (auglab.environment, auglab.energy) ---
hull:
  rho_ref: 1024.0
  compressibility_per_dbar: 5.0e-06
  thermal_expansion_per_degC: 6.9e-05
  T_ref_degC: 15.0
energy:
  pump_efficiency: 0.5
  pump_pressure_offset_pa: 0.0
  hotel_power_w: 0.5
  battery_capacity_wh: 800.0
  moving_mass_efficiency: 0.3
  moving_mass_energy_per_m: 100.0
  rudder_energy_per_rad: 2.0
provenance:
  actuators.rp_resolution: "estimated: 10 um, the resolution of a lead-screw battery drive with a position encoder; a command closer than this to the current target is not executed (uncertain by a factor 10)"
  actuators.pump_resolution: "estimated: 1 cc of pumped volume (about 1 g), the resolution of a glider buoyancy pump's volume measurement (uncertain by a factor 10)"
  actuators.rudder_resolution_deg: "estimated: 0.1 deg, a fin servo's command resolution (uncertain by a factor 3)"
  depth_rating: "published: Slocum G2 200 m (shallow) rating; the Slocum is built for 200 m or 1000 m (Teledyne Webb Research)"
  nominal: "estimated: the sample dives glide at 23-26 deg (real-data note); 0.3 m/s is mid-way between their dives (~0.24 m/s) and climbs (~0.45 m/s)"
  lateral_coefficients: "estimated: K_MY, K_MR of Graver's Slocum-like set (seed Table 4.3) with the fin's side force and the strip-theory damping of auglab.design.geometry.estimate; not identified on this vehicle"
  rudder_coefficients: "estimated: seed section 4.4.1 rudder coefficients, not identified on the Slocum fin"
  geometry.length: "published: Slocum G2 hull length 1.5 m (BCO-DMO instrument 863521, Slocum G2 glider)"
  geometry.radius: "published: Slocum G2 hull diameter 22 cm (BCO-DMO instrument 863521)"
  mass.m_h: "derived: the vehicle's 54 kg (BCO-DMO instrument 863521) less m_bar and m_b"
  mass.m_b: "estimated: the 200 m pump's cylinder half full at 0 cc (it moves +/-230 cc); uncertain by 0.1 kg"
  mass.m_bar: "published: Graver (2005) Slocum model moving mass 9 kg (seed Table 4.2)"
  mass.m_w: "published: seed section 3.2 (m_w = 0)"
  mass.m: "estimated: ballasted neutral at 0 cc pumped in rho_ref water (m = m_t = 54 kg); calibration fits the offset (volume_offset)"
  mass.m_f: "published: gliderflight DynamicGliderModel added masses k1 = 0.2, k2 = 0.92 of the glider mass (Merckelbach et al. 2019): 0.2 x 54 and 0.92 x 54 kg; m_f2 estimated equal to m_f3"
  mass.J: "published: Graver (2005) Slocum model inertias (seed Table 4.2); the calibration fits J2 from the transients at the inflections, at least the hull's added pitch inertia (auglab.calibration.hull_added_pitch_inertia)"
  positions.r_p: "published: Graver (2005) Slocum r_p3 = 0.05 m (seed Table 4.4); gives the sample dives' -0.4...-0.6 rad/inch pitch per battery travel; r_p1, r_p2 at the sensor's zero"
  positions.r_b: "estimated: the pump's cylinder sits in the nose, ~0.6 m ahead of the centre of the 1.5 m hull; uncertain by 0.15 m"
  positions.r_w: "published: seed section 3.2 (m_w = 0, position irrelevant)"
  hydrodynamics.K_L0: "published: gliderflight's lift has no zero-angle term (Merckelbach et al. 2019)"
  hydrodynamics.K_L: "derived: 1/2 rho S (a_w + a_h) with gliderflight defaults rho 1024, S 0.1 m^2, a_h 3.8, a_w(AR 7, Omega 43 deg) = 3.734 /rad"
  hydrodynamics.K_beta: "estimated: restoring side force of the tail fin (0.15 m high, 0.10 m chord, at x = -0.8 m on the 0.11 m hull; auglab.design.geometry.estimate at rho 1024, 0.3 m/s); factor 2"
  hydrodynamics.K_D0: "derived: 1/2 rho S C_D0 with gliderflight's reference C_D0 = 0.15 (REFERENCE_VALUES), rho 1024, S 0.1 m^2"
  hydrodynamics.K_D: "derived: 1/2 rho S C_D1 with gliderflight's parameterised C_D1 = a_w^2/(pi e AR) + C_D1,hull = 10.49 (e 0.8, AR 7, C_D1,hull 9.7)"
  hydrodynamics.K_M0: "published: seed Table 4.3 (no zero-angle pitch moment)"
  hydrodynamics.K_M: "published: Graver (2005) Slocum model (seed Table 4.3); not identified on this vehicle (the calibration can fit it: fit: [..., K_M])"
  hydrodynamics.K_MY: "estimated: Graver (2005) Slocum-like value (seed Table 4.3)"
  hydrodynamics.K_MR: "estimated: Graver (2005) Slocum-like value (seed Table 4.3)"
  hydrodynamics.K_q1: "estimated: roll damping of the wings (0.84 m span, 0.12 m chord, S = 0.1 m^2, AR 7 as gliderflight) and fin by strip theory (auglab.design.geometry.estimate at 0.3 m/s); factor 2"
  hydrodynamics.K_q2: "published: Graver (2005) Slocum model pitch damping (seed Table 4.3); the calibration fits it (with J2) from the transients at the inflections"
  hydrodynamics.K_q3: "estimated: yaw damping of the tail fin by strip theory (auglab.design.geometry.estimate, the fin of K_beta); factor 2. With the seed's K_beta = +20 and K_q = -20 the lateral mode is unstable in 0.3-0.45 m/s climbs"
  rudder.K_D_delta: "estimated: seed section 4.4.1 (Using a Rudder)"
  rudder.K_SF_delta: "estimated: seed section 4.4.1 (Using a Rudder)"
  rudder.K_MY_delta: "estimated: seed section 4.4.1 (Using a Rudder)"
  actuators.rp1_range: "published: Slocum battery travel limit f_battpos_safety_max 1.2 in, logged in the sample dbd files (x 0.0254 m/in)"
  actuators.rp2_range: "estimated: the G2 shallow has no roll battery; a few mm covers a static lateral trim"
  actuators.rp_accel_max: "estimated: lead-screw drive reaching its speed within 0.5 s"
  actuators.rp_speed_max: "published: Slocum masterdata f_battpos_nominal_vel 0.15 in/s, logged in the sample dbd files"
  actuators.mb_range: "derived: m_b -/+ 230 cc x rho_ref; the shallow pump's +/-230 cc (c_ballast_pumped limits logged in the sample dbd files)"
  actuators.pump_rate: "published: Slocum masterdata f_ballast_pumped_nominal_vel 43 cc/s (logged in amadeus' dbd file) x rho_ref"
  actuators.rudder_max_deg: "published: Slocum fin limit x_fin_max 0.43 rad, logged in the sample dbd files"
  actuators.rudder_rate_deg_s: "published: Slocum masterdata f_fin_nominal_vel 0.0981 rad/s, logged in the sample dbd files"
  g: "published: standard gravity 9.81 m/s^2 (gliderflight's G)"
  sensors.battpos_offset: "estimated: the battery-position sensor reads 0 with the pack above the centre of buoyancy; calibration fits it (rp1_offset)"
  sensors.battpos_scale: "published: m_battpos is the battery pack's travel in inches (Slocum masterdata); the reader converts 0.0254 m/inch"
  sensors.pumped_scale: "published: m_ballast_pumped is the displaced-volume change in cc (Slocum masterdata; gliderflight's buoyancy change); the reader converts 1e-6 m^3/cc"
  sensors.fin_scale: "published: m_fin is the fin angle in rad (Slocum masterdata); positive turns the glider to starboard as the model's rudder"
  sensors.battpos_delay_s: "estimated: 0, the logs as they are; auglab.calibrate fits it (battpos_delay): 2.9 s on amadeus, 4.9 s on sebastian (benchmarks/calibration.py), less than one 4.5 s engineering cycle"
  sensors.pumped_delay_s: "estimated: 0, the logs as they are; auglab.calibrate fits it (pumped_delay): 1.0 s on amadeus, 2.0 s on sebastian (benchmarks/calibration.py)"
  hull.rho_ref: "published: gliderflight's reference density RHO0 = 1024 kg/m^3"
  hull.compressibility_per_dbar: "published: gliderflight's default hull compressibility epsilon = 5e-10 /Pa (= 5e-6 /dbar; Merckelbach et al. 2019)"
  hull.thermal_expansion_per_degC: "estimated: 3 x the linear expansion of the aluminium hull (23e-6 /K); uncertain by a factor 2"
  hull.T_ref_degC: "estimated: 15 degC, about the sample dives' bottom water"
  energy.pump_efficiency: "estimated: shallow piston pump; uncertain by a factor 2"
  energy.pump_pressure_offset_pa: "estimated: zero, the pump works against the sea pressure only"
  energy.hotel_power_w: "estimated: typical 0.3-1 W glider hotel load"
  energy.battery_capacity_wh: "estimated: alkaline pack of a shallow Slocum; uncertain by a factor 2"
  energy.moving_mass_efficiency: "estimated: lead-screw drive"
  energy.moving_mass_energy_per_m: "estimated: ~1 W pitch motor moving 1 cm/s"
  energy.rudder_energy_per_rad: "estimated: small fin servo"
