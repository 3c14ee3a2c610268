# Beyond the paper: the 17 curve variables plus five further RTAB-Map parameters, and a fitness
# that charges false positives (needs ground truth). The GA itself keeps the paper's settings.
ga:
  population: 3                # individuals per generation (at least 2)
  generations: 10              # generations evaluated (population * generations evaluations)
  tournament_size: 2           # contestants per tournament, drawn with replacement; best wins
  crossover_probability: 0.9   # chance a pair of parents is recombined (two-point crossover)
  mutation_probability: 0.01   # chance each bit is flipped, independently
  elitism: false               # true carries the best over, evaluated again (noisy fitness)
  seed: 1                      # fixes the whole run (initial population and every operator)
extended: true                 # append extended_genes after LC, D1..D16
# name (an RTAB-Map parameter), min, max, integer (round to the nearest integer), bits (1..32).
extended_genes:
  - {name: Rtabmap/LoopThr, min: 0.02, max: 0.5, integer: false, bits: 16}
  - {name: Mem/STMSize, min: 2, max: 20, integer: true, bits: 16}
  - {name: Vis/MinInliers, min: 6, max: 40, integer: true, bits: 16}
  - {name: Mem/RehearsalSimilarity, min: 0.2, max: 0.9, integer: false, bits: 16}
  - {name: Kp/MaxFeatures, min: 100, max: 1000, integer: true, bits: 16}
fitness:
  kind: precision_aware        # true positives minus penalty * false positives
  false_positive_penalty: 2.0  # one wrong closure costs two right ones
evaluation:
  timeout_s: 120               # robot time one episode may take, s
  max_attempts: 3              # tries of one individual (failures, timeouts) before giving up
  same_noise: false            # true: every evaluation sees the same simulated episode
