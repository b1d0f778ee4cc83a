# The LEXPOL paper's result tables (mean success +- stderr over seeds, protocol of CARE), keyed
# by benchmark and budget (environment steps per task), then by our method names. The paper's
# single-task SAC upper bound has no row in these tables.
MT10:
  100000:
    mtsac: [0.10, 0.02]
    soft_modularization: [0.35, 0.042]
    film: [0.24, 0.031]
    care: [0.35, 0.038]
    amesac: [0.29, 0.056]
    lexpol: [0.39, 0.052]
    lexpol_care: [0.30, 0.029]
  2000000:
    mtsac: [0.45, 0.051]
    soft_modularization: [0.71, 0.062]
    film: [0.72, 0.072]
    care: [0.82, 0.054]
    amesac: [0.78, 0.034]
    lexpol: [0.86, 0.063]
    lexpol_care: [0.90, 0.075]
MT50:
  100000:
    mtsac: [0.09, 0.0072]
    soft_modularization: [0.21, 0.038]
    film: [0.16, 0.026]
    care: [0.38, 0.082]
    amesac: [0.35, 0.018]
    lexpol: [0.42, 0.012]
    lexpol_care: [0.33, 0.081]
  2000000:
    mtsac: [0.30, 0.069]
    soft_modularization: [0.50, 0.030]
    film: [0.42, 0.023]
    care: [0.56, 0.032]
    amesac: [0.53, 0.059]
    lexpol: [0.64, 0.057]
    lexpol_care: [0.68, 0.049]
