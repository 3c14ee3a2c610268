# evoloop's method over RTAB-Map's own parameters only, so that best_rtabmap.ini pastes into
# RTAB-Map unchanged (docs/ga.md "evoloop's method"): the robot's budget of 30 episodes spent on 15
# candidates scored on 2 episodes each, starting from RTAB-Map's defaults, keeping the best, with
# genes for what moves the count and a fitness that charges false loop closures.
mode: evoloop-portable
ga:
  population: 6                # RTAB-Map's defaults, the loosest corner, 4 random
  generations: 4               # 6 + 3 x 3 = 15 candidates
  tournament_size: 2
  crossover_probability: 0.9
  mutation_probability: 0.03   # about 1.1 of the 36 bits of a child
  elitism: keep                # the best are carried with their scores (same episodes for all)
  elites: 3                    # ... three of them: 3 new candidates per generation
  seed_with_defaults: true     # generation 0 holds RTAB-Map's defaults: the run cannot end below
  seed: 1
curve: gaussian                # LC and a width reshaping RTAB-Map's own curve (2 genes, not 17)
extended: true
# Each range has RTAB-Map's default at one end and goes towards what can add loop closures
# (looser verification, more and weaker features); Rtabmap/LoopThr only goes stricter: a looser
# threshold's extra closures are the false ones that verification hides in RGB-D and lets through
# without depth, so a simulated RGB-D episode cannot judge it.
# The GFTT ranges go only as far as real images allow: on the corridor's calibration part, the
# weaker and denser corners added wrong loop closures (bench/gftt_calibration.sh, docs/ga.md).
extended_genes:
  - {name: Rtabmap/LoopThr, min: 0.11, max: 0.2, integer: false, bits: 5, decimals: 3}
  - {name: Vis/MinInliers, min: 6, max: 20, integer: true, bits: 4, decimals: -1}
  - {name: Vis/MaxFeatures, min: 1000, max: 2000, integer: true, bits: 3, decimals: -1}
  - {name: Vis/PnPReprojError, min: 2, max: 5, integer: false, bits: 4, decimals: 1}
  - {name: Kp/MaxFeatures, min: 500, max: 1000, integer: true, bits: 3, decimals: -1}
  - {name: GFTT/QualityLevel, min: 0.0003, max: 0.001, integer: false, bits: 3, decimals: 4}
  - {name: GFTT/MinDistance, min: 6, max: 7, integer: true, bits: 1, decimals: -1}
  - {name: Mem/STMSize, min: 5, max: 10, integer: true, bits: 3, decimals: -1}
fixed_parameters: {}
# Generation 0 after RTAB-Map's defaults: the loosest corner, every range at its end away from
# the default (Rtabmap/LoopThr, whose range only goes stricter, at the default). The two bracket
# the trade-off the fitness weighs; their children try subsets of the loosened genes.
seed_individuals:
  - {Vis/MinInliers: 6, Vis/MaxFeatures: 2000, Vis/PnPReprojError: 5, Kp/MaxFeatures: 1000,
     GFTT/QualityLevel: 0.0003, GFTT/MinDistance: 6, Mem/STMSize: 5}
fitness:
  kind: precision_aware        # true positives minus penalty * false positives
  false_positive_penalty: 2.0
  judge: auto                  # the true poses in the simulator, the odometry on a real robot
evaluation:
  timeout_s: 120
  max_attempts: 3
  same_noise: false
  start_headings_deg: [0, 189] # two episodes per candidate; 189 = half a frame's 18 deg off
