# MLflow tracking. uri null: embedded sqlite store ${paths.runs_dir}/mlflow.db, artifacts beside it.
enabled: true
uri: ${oc.env:MLFLOW_TRACKING_URI,null}   # e.g. http://127.0.0.1:5000
# auto: the thesis preset (thesis/fig4_11), else the study's name (receptance); a sweep's jobs go to
# their parent's experiment. Any other value names the experiment (docs/tracking.md).
experiment: auto
