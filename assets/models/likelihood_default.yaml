# Hand-set starting likelihood model for push evaluation (paper Sec. V-D).
#
# Read by singulate::perception::LikelihoodModel. It will be replaced by a model learned
# from labelled pushes (the training issue); until then these numbers were chosen by hand:
#
# - Each histogram counts 30 pseudo-examples of the dense score (fraction of the target's
#   before points that the best rigid transform explains) in 10 bins of width 0.1.
# - Large motions (translation >= 2 cm or rotation >= 10 deg): a single rigid item is
#   explained by one transform, so its scores pile up in 0.7..1.0 (noisy pile edges and
#   changed partial views keep it from always reaching 1). Several items shift relative to
#   each other, so one transform explains only part of the unit: scores spread over
#   0.0..0.7 with a thin tail above. A score of 0.95 gives a ratio of about 7.5, one of 0.4
#   about 0.4; one clear push is enough for the paper's threshold of 6, two muddy ones are not.
# - Small motions: a near-null transform explains both single and multi-item piles, so the
#   two histograms are almost equal (spread over the upper half, with a little mass
#   everywhere) and the ratio stays within 0.86..1.17.
# - smoothing adds one pseudo-count per bin so no score gives a zero or infinite ratio.
# - The 2 cm / 10 deg split is about a third of a typical push (5-8 cm) and well above the
#   dense match radius (6 mm), where a null motion still scores high.
score_bins: 10
smoothing: 1
motion_split:
  translation_m: 0.02
  rotation_deg: 10
small_motion:
  single: [1, 1, 1, 2, 2, 3, 4, 5, 5, 6]
  multiple: [1, 1, 1, 2, 2, 3, 4, 5, 6, 5]
large_motion:
  single: [0, 0, 0, 0, 1, 1, 2, 4, 8, 14]
  multiple: [3, 4, 5, 5, 4, 3, 2, 2, 1, 1]
