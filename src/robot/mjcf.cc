#include "robot/mjcf.h"

#include <tinyxml2.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "common/json_file.h"

namespace curious::robot {
namespace {

void warn_on_stderr(const char* message) { std::fprintf(stderr, "MuJoCo: %s\n", message); }

std::runtime_error model_error(const std::string& path, const std::string& what) {
  return std::runtime_error("model '" + path + "': " + what);
}

tinyxml2::XMLElement* mujoco_root(tinyxml2::XMLDocument& doc, const std::string& path) {
  tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::strcmp(root->Name(), "mujoco") != 0) {
    throw model_error(path, "the root element is not <mujoco>");
  }
  return root;
}

void load_document(tinyxml2::XMLDocument& doc, const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("model file '" + path + "' does not exist");
  }
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error("cannot load model '" + path +
                             "': " + common::one_line(doc.ErrorStr()));
  }
}

// Depth first, in document order: the first <body name="name"> under `element`.
tinyxml2::XMLElement* find_body(tinyxml2::XMLElement* element, const std::string& name) {
  for (auto* child = element->FirstChildElement(); child; child = child->NextSiblingElement()) {
    if (std::strcmp(child->Name(), "body") == 0) {
      const char* attribute = child->Attribute("name");
      if (attribute && name == attribute) return child;
    }
    if (auto* found = find_body(child, name)) return found;
  }
  return nullptr;
}

void fix_root(tinyxml2::XMLElement* root, const std::string& body_name, const std::string& path) {
  tinyxml2::XMLElement* body = find_body(root, body_name);
  if (!body) throw model_error(path, "has no body '" + body_name + "' to fix to the world");
  int removed = 0;
  for (auto* child = body->FirstChildElement(); child;) {
    auto* next = child->NextSiblingElement();
    const char* type = child->Attribute("type");
    const bool free =
        std::strcmp(child->Name(), "freejoint") == 0 ||
        (std::strcmp(child->Name(), "joint") == 0 && type && std::strcmp(type, "free") == 0);
    if (free) {
      body->DeleteChild(child);
      ++removed;
    }
    child = next;
  }
  if (removed == 0) throw model_error(path, "body '" + body_name + "' has no free joint");
}

void append_children(tinyxml2::XMLElement* to, const tinyxml2::XMLElement* from,
                     tinyxml2::XMLDocument& doc) {
  for (auto* child = from->FirstChild(); child; child = child->NextSibling()) {
    to->InsertEndChild(child->DeepClone(&doc));
  }
}

}  // namespace

MjcfSource compose_mjcf(const std::string& path, const MjcfEdits& edits) {
  if (edits.empty()) return {path, ""};
  tinyxml2::XMLDocument doc;
  load_document(doc, path);
  tinyxml2::XMLElement* root = mujoco_root(doc, path);
  if (!edits.fixed_root_body.empty()) fix_root(root, edits.fixed_root_body, path);
  for (const std::string& file : edits.fragment_files) {
    tinyxml2::XMLDocument fragment;
    load_document(fragment, file);
    append_children(root, mujoco_root(fragment, file), doc);
  }
  if (!edits.worldbody_fragments.empty()) {
    tinyxml2::XMLElement* worldbody = doc.NewElement("worldbody");
    for (const std::string& text : edits.worldbody_fragments) {
      tinyxml2::XMLDocument fragment;
      const std::string wrapped = "<worldbody>" + text + "</worldbody>";
      if (fragment.Parse(wrapped.c_str()) != tinyxml2::XML_SUCCESS) {
        throw model_error(
            path, "a scene fragment is not valid XML: " + common::one_line(fragment.ErrorStr()));
      }
      append_children(worldbody, fragment.RootElement(), doc);
    }
    root->InsertEndChild(worldbody);
  }
  if (!edits.excluded_body_pairs.empty()) {
    tinyxml2::XMLElement* contact = doc.NewElement("contact");
    for (const auto& [body1, body2] : edits.excluded_body_pairs) {
      tinyxml2::XMLElement* exclude = doc.NewElement("exclude");
      exclude->SetAttribute("body1", body1.c_str());
      exclude->SetAttribute("body2", body2.c_str());
      contact->InsertEndChild(exclude);
    }
    root->InsertEndChild(contact);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return {path, printer.CStr()};
}

MjModelPtr load_mjcf(const MjcfSource& source) {
  // MuJoCo's default prints warnings to stdout, into the JSON a command prints.
  mju_user_warning = warn_on_stderr;
  const std::string& path = source.path;
  char error[1000] = "";
  MjModelPtr model;
  if (source.text.empty()) {
    if (!std::filesystem::exists(path)) {
      throw std::runtime_error("model file '" + path + "' does not exist");
    }
    model.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  } else {
    // The virtual file system keeps 2000 file names of 1000 bytes: too big for the stack.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const int size = static_cast<int>(source.text.size());
    if (mj_makeEmptyFileVFS(vfs.get(), path.c_str(), size) != 0) {
      throw std::runtime_error("cannot load model '" + path + "': virtual file system refused it");
    }
    const int index = mj_findFileVFS(vfs.get(), path.c_str());
    std::memcpy(vfs->filedata[index], source.text.data(), source.text.size());
    // Loaded under its own path: MuJoCo finds it in the VFS, and its includes and assets
    // relative to that path's folder on disk.
    model.reset(mj_loadXML(path.c_str(), vfs.get(), error, sizeof(error)));
    mj_deleteVFS(vfs.get());
  }
  if (!model)
    throw std::runtime_error("cannot load model '" + path + "': " + common::one_line(error));
  return model;
}

}  // namespace curious::robot
