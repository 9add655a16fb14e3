// Umbrella header for the Fido learning library.
#pragma once

#include "fido/control_system.h"
#include "fido/delayed_credit.h"
#include "fido/discrete_q_learner.h"
#include "fido/errors.h"
#include "fido/kernel_q_learner.h"
#include "fido/learner.h"
#include "fido/model_file.h"
#include "fido/nn/activation.h"
#include "fido/nn/network.h"
#include "fido/nn/parameters.h"
#include "fido/nn/trainer.h"
#include "fido/rl/wire_fitting.h"
#include "fido/rng.h"
#include "fido/version.h"
