# automow_planning's node parameters that override code defaults (README tables; defaults in
# automow_planning.plan.PlannerParams and automow_planning.blade.BladeParams).
path_planner:
  # lane spacing = cutter diameter - overlap [m]. 0.10 for the full stack: amcl in a SLAM map of
  # the lawn is 0.2-0.3 m off the truth, and with 0.03 (enough with ground-truth poses) the true
  # path left uncut stripes between the lanes (demo: 53.5 % -> 66.9 % of the cut area, plan
  # 207 -> 284 m, with max_position_variance 0.04 -> 0.09 and move_base's back-off fix).
  overlap: 0.10
  perimeter_laps: 1
  # robot outline to an occupied map cell [m]. 0.15, not the code's 0.05, for move_base: on a
  # ring 0.05 m off the SLAM map's cherry tree its local planner found every trajectory colliding
  # with the tree as the live scans saw it (56 stuck recoveries, then amcl lost the robot 1.8 m ->
  # 7 m: session 7's demo 2); a plan of that map covers 96.4 % of its cut area (0.05: 97.7 %).
  body_clearance: 0.15
  # [m] isolated map obstacles narrower than this, unless mapped all round, are planned round as
  # a disc this wide. The
  # mapping drive passes garden_default's apple tree (0.30 m trunk) 2 m off, and in both of
  # session 9's first runs the SLAM map had it as one cell: the lanes round that cell ran into
  # the real trunk behind it, move_base stalled there (bumper contact, recoveries) and amcl lost
  # the robot (0.5-2.5 m in run A, for good in run A2). On run A2's map 0.4 grows the two trees
  # (not the shrub's scattered cells) and the plan's swaths cover 95.7 % of the cut area instead
  # of 96.8 % (0.5: 95.1 %, two cells beside the cherry tree left out).
  min_obstacle_size: 0.4
  goal_timeout: 30.0          # [s] plus goal_timeout_per_metre of the distance
  goal_timeout_per_metre: 10.0
  retries: 1
  # Three touch-up rounds: each goes over what the one before left (demo session 6: one round
  # ended at 87.7 % of the cut area in the robot's own map, 3.2 m^2 of it out of reach; session
  # 8: 83.0 -> 91.5 -> 93.2 % true coverage after rounds 1 and 2). A third round planned over
  # session 8's final coverage map: 20 passes, 34 m, its swaths cover 1.27 m^2 (2.5 %) of what
  # was truly left uncut, if driven exactly.
  touch_up_passes: 3
  # The last two rounds then drive spurs (straight in, backed straight out: move_base's reverse
  # leg) at 0.10 m body clearance, not the plan's 0.15, into what no pass reaches: the rings round
  # the trunks and the shrub, which the demo judges at 0.05 (cuttable_area). Over session 8's
  # final map spurs add 0.40 m^2 of the truly uncut ground at 0.10 (0.15: +0.15, 0.05: +0.68);
  # over session 10 run 3's final map the robot's own judged share goes 0.960 -> 0.965 at 0.10
  # and 0.972 at 0.05, but 0.05 failed in the demo (session 11 run 4: move_base found no safe
  # command in the spurs round the apple tree and amcl lost the robot backing out of one, 300 s).
  # The second spur round goes over what the first one's spurs missed.
  touch_up_spur_min_area: 0.02
  touch_up_spur_clearance: 0.10
  touch_up_spur_rounds: 2
  # Ring spurs first in those rounds (ring.py): in along a tangent, an arc round a small island
  # (a trunk) with the body's side 0.08 m off its mapped hull, backed out along the arc's end
  # tangent; goals every 0.15 m on the arc (move_base, which plans straight to each goal and
  # bends its plans outward, held the arc). small_lawn, our move_base in the simulator with
  # ground-truth poses over the plan's exact swaths: 0.938 -> 0.978 of the cuttable area (straight
  # spurs at 0.10 alone: 0.949), 0 contacts, the body at least 0.068 m off the true trunk; at
  # 0.05-0.06 m two goals timed out, at 0.10 0.974.
  touch_up_ring_clearance: 0.08
  ring_goal_spacing: 0.15
  # [m] stops reached along a straight leg (spur and lane ends, lap corners) are sent this much
  # further along it, so move_base (done within xy_goal_tolerance 0.1) stops at them, not 0.1 m
  # short: small_lawn left a 0.1-0.15 m strip uncut at its east end, reached only by spurs.
  stop_goal_lead: 0.08
cutter_control:
  # [m^2]; 0.04 (0.2 m std) switched the blade off for 16 % of the demo's mow in the open lawn,
  # where amcl's cloud is wide (its true error was 0.23-0.31 m RMSE throughout). The cut area lies
  # cut_offset inside the recorded boundary, which the operator drives about 1 m inside the
  # lawn's real edge.
  max_position_variance: 0.09
  rate: 20.0                  # [Hz]: state_mux drops the input after 1.5 s
cutting_coverage:
  resolution: 0.05            # [m]
