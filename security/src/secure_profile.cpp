#include "helix/security/secure_profile.hpp"

#include <tinyxml2.h>

#include <cstring>

#include "helix/input_error.hpp"

namespace helix::security {

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

XMLElement* find_participant(XMLElement* profiles, const std::string& name) {
  for (XMLElement* p = profiles->FirstChildElement("participant"); p != nullptr;
       p = p->NextSiblingElement("participant")) {
    const char* attribute = p->Attribute("profile_name");
    if (attribute != nullptr && name == attribute) return p;
  }
  return nullptr;
}

XMLElement* child(XMLElement* parent, const char* name) {
  XMLElement* found = parent->FirstChildElement(name);
  return found != nullptr ? found : parent->InsertNewChildElement(name);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files) {
  auto uri = [](const std::string& path) { return "file://" + path; };
  return {
      {property::kAuthPlugin, property::kAuthPluginValue},
      {property::kIdentityCa, uri(files.identity_ca)},
      {property::kIdentityCertificate, uri(files.identity_certificate)},
      {property::kPrivateKey, uri(files.private_key)},
      {property::kAccessPlugin, property::kAccessPluginValue},
      {property::kPermissionsCa, uri(files.permissions_ca)},
      {property::kGovernance, uri(files.governance)},
      {property::kPermissions, uri(files.permissions)},
      {property::kCryptoPlugin, property::kCryptoPluginValue},
  };
}

std::string secure_profile_xml(const std::string& base_file, const std::string& base_profile_name,
                               const SecurityFiles& files) {
  XMLDocument base;
  if (base.LoadFile(base_file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(base_file, base.ErrorLineNum(), "", std::string("not readable XML: ") + base.ErrorStr());
  }
  XMLElement* base_root = base.RootElement();
  XMLElement* base_profiles = base_root != nullptr ? base_root->FirstChildElement("profiles") : nullptr;
  XMLElement* base_participant = base_profiles != nullptr ? find_participant(base_profiles, base_profile_name) : nullptr;
  if (base_participant == nullptr) {
    throw InputError(base_file, 0, "profile_name", "no participant profile named '" + base_profile_name + "'");
  }

  XMLDocument out;
  out.InsertEndChild(out.NewDeclaration());
  const std::string comment =
      "\n  Written by `helix security`: the participant profile '" + std::string(kSecureProfileName) +
      "' is '" + base_profile_name + "' of\n  " + base_file +
      "\n  with the DDS Security plugins on (PKI-DH, Access-Permissions, AES-GCM-GMAC).\n"
      "  helixd refuses to start when any of these files does not check out.\n";
  out.InsertEndChild(out.NewComment(comment.c_str()));
  XMLElement* root = out.NewElement("dds");
  out.InsertEndChild(root);
  if (const char* ns = base_root->Attribute("xmlns"); ns != nullptr) root->SetAttribute("xmlns", ns);
  XMLElement* profiles = root->InsertNewChildElement("profiles");
  if (XMLElement* transports = base_profiles->FirstChildElement("transport_descriptors"); transports != nullptr) {
    profiles->InsertEndChild(transports->DeepClone(&out));
  }
  XMLElement* participant = base_participant->DeepClone(&out)->ToElement();
  profiles->InsertEndChild(participant);
  participant->SetAttribute("profile_name", kSecureProfileName);
  participant->DeleteAttribute("is_default_profile");

  XMLElement* rtps = child(participant, "rtps");
  XMLElement* properties = child(child(rtps, "propertiesPolicy"), "properties");
  for (XMLElement* p = properties->FirstChildElement("property"); p != nullptr; p = p->NextSiblingElement("property")) {
    const XMLElement* name = p->FirstChildElement("name");
    if (name != nullptr && name->GetText() != nullptr &&
        std::strncmp(name->GetText(), property::kPrefix, std::strlen(property::kPrefix)) == 0) {
      throw InputError(base_file, p->GetLineNum(), name->GetText(),
                       "the base profile already has security properties");
    }
  }
  for (const auto& [name, value] : security_properties(files)) {
    XMLElement* p = properties->InsertNewChildElement("property");
    p->InsertNewChildElement("name")->SetText(name.c_str());
    p->InsertNewChildElement("value")->SetText(value.c_str());
  }
  tinyxml2::XMLPrinter printer;
  out.Print(&printer);
  return printer.CStr();
}

}  // namespace helix::security
