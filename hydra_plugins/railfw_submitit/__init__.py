"""railfw's launchers for Hydra's submitit plugin (railfw.app.submitit_launcher says what they do)."""
