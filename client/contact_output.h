// The outputs of one contact evaluation, shared by every command that shows one: JSON, a text
// table, and the slip/work map of the thesis' Figs. 17-18.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "client/svg_plot.h"
#include "sim/contact/evaluate.h"

namespace wheelwear::client {

// "fastsim-exact" (FASTSIM corrected to the exact theory) or "fastsim", as outputs name them.
const char* CreepForceModelName(contact::FastsimCorrection correction);

// Keys: fx_n, fy_n, mz_n_m, a_m, b_m, p0_pa, work_global_n, work_local_n, k_hat,
// slip_area_fraction, creep_force_model, strips [{y_m, work_n}] (work per unit distance rolled,
// scaled by K-hat as in (4.18) so that the strips add up to work_global_n), and the Kalker
// coefficients used.
nlohmann::json ContactToJson(const contact::ContactCase& c,
                             const contact::ContactEvaluation& evaluation,
                             const contact::FastsimField& field);

std::string ContactToTable(const contact::ContactCase& c,
                           const contact::ContactEvaluation& evaluation,
                           const contact::FastsimField& field);

Figure ContactMapFigure(const contact::ContactCase& c, const contact::ContactEvaluation& evaluation,
                        const contact::FastsimField& field);

}  // namespace wheelwear::client
