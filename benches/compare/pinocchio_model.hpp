// The robot as a Pinocchio model, rebuilt from dump_model.py's plain-number file with addJoint /
// appendBodyToJoint (nothing of the `pin` wheel is linked); shared by pinocchio_bench.cpp and
// pinocchio_casadi_gen.cpp. Include after the Pinocchio headers.
#ifndef PINOCCHIO_MODEL_HPP
#define PINOCCHIO_MODEL_HPP
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <pinocchio/multibody.hpp>

#include "bench_common.h"

static void fail(const std::string& msg) {
  std::fprintf(stderr, "%s: %s\n", PROGRAM_NAME, msg.c_str());
  std::exit(1);
}

static pinocchio::Model load_model(const char* path) {
  std::ifstream in(path);
  if (!in) fail(std::string("cannot open ") + path);
  std::string magic;
  int version, nq, nv, nj;
  in >> magic >> version >> nq >> nv >> nj;
  if (magic != "pinocchio-model" || version != 1) fail("bad model file");
  namespace pin = pinocchio;
  pin::Model model;
  for (int i = 0; i < nj; ++i) {
    std::string name, type;
    int parent;
    Eigen::Vector3d axis, p, lever;
    Eigen::Matrix3d R, I;
    double mass;
    in >> name >> type >> parent;
    for (int k = 0; k < 3; ++k) in >> axis[k];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) in >> R(r, c);
    for (int k = 0; k < 3; ++k) in >> p[k];
    in >> mass;
    for (int k = 0; k < 3; ++k) in >> lever[k];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) in >> I(r, c);
    if (!in) fail("truncated model file");
    const pin::SE3 placement(R, p);
    pin::JointIndex id;
    if (type == "FreeFlyer") id = model.addJoint(parent, pin::JointModelFreeFlyer(), placement, name);
    else if (type == "RX") id = model.addJoint(parent, pin::JointModelRX(), placement, name);
    else if (type == "RY") id = model.addJoint(parent, pin::JointModelRY(), placement, name);
    else if (type == "RZ") id = model.addJoint(parent, pin::JointModelRZ(), placement, name);
    else if (type == "RevoluteUnaligned")
      id = model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis), placement, name);
    else if (type == "PX") id = model.addJoint(parent, pin::JointModelPX(), placement, name);
    else if (type == "PY") id = model.addJoint(parent, pin::JointModelPY(), placement, name);
    else if (type == "PZ") id = model.addJoint(parent, pin::JointModelPZ(), placement, name);
    else if (type == "PrismaticUnaligned")
      id = model.addJoint(parent, pin::JointModelPrismaticUnaligned(axis), placement, name);
    else fail("unsupported joint type " + type);
    model.appendBodyToJoint(id, pin::Inertia(mass, lever, I), pin::SE3::Identity());
  }
  for (int k = 0; k < model.nv; ++k) in >> model.armature[k];
  if (!in) fail("truncated armature");
  if (model.nq != nq || model.nv != nv) fail("nq / nv mismatch");
  return model;
}

#endif
