# Table I grasp labels, Table II rows, batch results and reports.
singulate_folder_library(singulate_metrics FOLDER src/metrics
  SOURCES
  grasp_outcome.cc
  table2.cc
  batch_merge.cc
  batch_results.cc
  statistics.cc
  paper_table2.cc
  report.cc
  report_output.cc
  report_html.cc
  grasps_by_type.cc
  episode_pushes.cc
  DEPENDS singulate_decision)
