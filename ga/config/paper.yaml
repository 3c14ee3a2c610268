# The paper's GA (Table 1 and Table 2): binary chromosome of LC, D1..D16 (16 bits each),
# population 3, 10 generations, fitness = number of loop closures. Every key is present; a
# missing key takes the same default, an unknown key is an error.
ga:
  population: 3                # individuals per generation (at least 2)
  generations: 10              # generations evaluated (population * generations evaluations)
  tournament_size: 2           # contestants per tournament, drawn with replacement; best wins
  crossover_probability: 0.9   # chance a pair of parents is recombined (two-point crossover)
  mutation_probability: 0.01   # chance each bit is flipped, independently
  elitism: false               # the paper replaces the whole population each generation
  seed: 1                      # fixes the whole run (initial population and every operator)
# false: the 17 Bayes/PredictionLC variables only. true appends extended_genes.
extended: false
# Used only when extended is true; a list here replaces the default list as a whole. Each gene:
# name (an RTAB-Map parameter), min, max, integer (round to the nearest integer), bits (1..32).
extended_genes:
  - {name: Rtabmap/LoopThr, min: 0.02, max: 0.5, integer: false, bits: 16}
  - {name: Mem/STMSize, min: 2, max: 20, integer: true, bits: 16}
  - {name: Vis/MinInliers, min: 6, max: 40, integer: true, bits: 16}
  - {name: Mem/RehearsalSimilarity, min: 0.2, max: 0.9, integer: false, bits: 16}
  - {name: Kp/MaxFeatures, min: 100, max: 1000, integer: true, bits: 16}
fitness:
  kind: loop_closures          # loop_closures (the paper) or precision_aware (needs ground truth)
  false_positive_penalty: 2.0  # precision_aware only: fitness = TP - penalty * FP
evaluation:
  timeout_s: 120               # robot time one episode may take, s
  max_attempts: 3              # tries of one individual (failures, timeouts) before giving up
  same_noise: false            # true: every evaluation sees the same simulated episode
