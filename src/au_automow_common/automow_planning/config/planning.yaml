# automow_planning's node parameters that override code defaults (README tables; defaults in
# automow_planning.plan.PlannerParams and automow_planning.blade.BladeParams).
path_planner:
  overlap: 0.03               # lane spacing = cutter diameter - overlap [m]
  perimeter_laps: 1
  body_clearance: 0.05        # robot outline to an occupied map cell [m]
  goal_timeout: 30.0          # [s] plus goal_timeout_per_metre of the distance
  goal_timeout_per_metre: 10.0
  retries: 1
cutter_control:
  max_position_variance: 0.04 # [m^2]
  rate: 20.0                  # [Hz]: state_mux drops the input after 1.5 s
cutting_coverage:
  resolution: 0.05            # [m]
