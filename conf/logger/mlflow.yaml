# MLflow (torchrl MLFlowLogger): one MLflow run per app run, named after the run directory.
# tracking_uri null: a file store in the run directory, file:<run>/<dir>; share one across runs with e.g.
# logger.tracking_uri=file:$PWD/runs/mlruns (or sqlite:///mlflow.db with the full mlflow package).
# Needs mlflow (pip install 'ahc[tracking]': mlflow-skinny). File stores are in maintenance mode since
# MLflow 3.x and refused unless MLFLOW_ALLOW_FILE_STORE=true, which ahc sets for file: URIs (docs/tracking.md).
kind: mlflow
exp_name: null        # the MLflow experiment (null: the app's name, ahc-train | ahc-evaluate | ahc-report)
dir: mlruns           # the file store, relative to the run directory, when tracking_uri is null
tracking_uri: null
log_hparams: true     # the resolved config, flattened, as the run's params
log_final: true
