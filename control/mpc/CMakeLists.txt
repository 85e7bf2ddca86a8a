# Header-only templates (sizes are compile-time); nothing to add to usv_control's sources yet.
