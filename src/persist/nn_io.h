// Encoding of the network and trainer types inside a model payload.
#pragma once

#include "fido/nn/network.h"
#include "fido/nn/trainer.h"
#include "persist/byte_io.h"

namespace fido::persist {

void write_parameters(ByteWriter& w, const nn::Parameters& p);
nn::Parameters read_parameters(ByteReader& r, const char* what);

void write_network(ByteWriter& w, const nn::Network& net);
nn::Network read_network(ByteReader& r);

void write_trainer_config(ByteWriter& w, const nn::TrainerConfig& c);
nn::TrainerConfig read_trainer_config(ByteReader& r);

// The trainer's state; its config is written with the owning learner's config.
void write_trainer_state(ByteWriter& w, const nn::Trainer& t);
// Reads the state into `t`, which already holds its config. Rejects a state whose shape does not
// match `net` (an empty state is allowed: the trainer has not stepped yet).
void read_trainer_state(ByteReader& r, nn::Trainer& t, const nn::Network& net);

nn::Activation read_activation(ByteReader& r);

}  // namespace fido::persist
