# MLflow tracking. uri null: embedded sqlite store ${paths.runs_dir}/mlflow.db, artifacts beside it.
enabled: true
uri: ${oc.env:MLFLOW_TRACKING_URI,null}   # e.g. http://127.0.0.1:5000
experiment: railfw
