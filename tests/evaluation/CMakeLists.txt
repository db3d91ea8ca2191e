dingdent_test(NAME evaluation
  SOURCES test_detection_matcher.cpp test_evaluation_files.cpp test_suite_table.cpp test_target_scope.cpp test_evaluate_cli.cpp test_score_statistics.cpp test_corpus_scores.cpp test_candidate_evidence.cpp
  LIBS dingdent::evaluation)
