# Verification cases (label: verification); each folder is added here.
