// The outputs of one contact evaluation, shared by every command that shows one: JSON, a text
// table, and the slip/work map of the thesis' Figs. 17-18.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "client/svg_plot.h"
#include "wheelwear/v1/contact.pb.h"

namespace wheelwear::client {

// Keys: fx_n, fy_n, mz_n_m, a_m, b_m, p0_pa, work_global_n, work_local_n, k_hat,
// slip_area_fraction, creep_force_model, strips [{y_m, work_n}] (work per unit distance rolled,
// scaled by K-hat as in (4.18) so that the strips add up to work_global_n), the Kalker
// coefficients and the grid used, and with the exact theory beside it, `exact`.
nlohmann::json ContactToJson(const wheelwear::v1::EvaluateContactResponse& r);

std::string ContactToTable(const wheelwear::v1::EvaluateContactRequest& request,
                           const wheelwear::v1::EvaluateContactResponse& r);

// Needs the response's cells (the request's with_cells).
Figure ContactMapFigure(const wheelwear::v1::EvaluateContactRequest& request,
                        const wheelwear::v1::EvaluateContactResponse& r);

}  // namespace wheelwear::client
