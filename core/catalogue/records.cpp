// The metadata fields by name (records.h).
#include "catalogue/records.h"

#include <algorithm>

namespace lithoscan::cat {
namespace {

std::string* standardField(ArtifactMetadata& m, const std::string& name) {
    if (name == "inventory") return &m.inventory;
    if (name == "collection") return &m.collection;
    if (name == "site") return &m.site;
    if (name == "context") return &m.context;
    if (name == "square") return &m.square;
    if (name == "material") return &m.material;
    if (name == "class") return &m.typology;
    if (name == "description") return &m.description;
    if (name == "finder") return &m.finder;
    if (name == "find_date") return &m.findDate;
    if (name == "storage") return &m.storage;
    if (name == "notes") return &m.notes;
    return nullptr;
}

}  // namespace

const std::vector<std::string>& standardFieldNames() {
    static const std::vector<std::string> names{"inventory", "collection", "site",   "context", "square", "material",
                                                "class",     "description", "finder", "find_date", "storage", "notes"};
    return names;
}

bool isStandardField(const std::string& name) {
    const auto& n = standardFieldNames();
    return std::find(n.begin(), n.end(), name) != n.end();
}

std::string fieldValue(const ArtifactMetadata& m, const std::string& name) {
    if (const std::string* f = standardField(const_cast<ArtifactMetadata&>(m), name)) return *f;
    const auto it = m.fields.find(name);
    return it == m.fields.end() ? std::string() : it->second;
}

void setFieldValue(ArtifactMetadata& m, const std::string& name, const std::string& value) {
    if (std::string* f = standardField(m, name)) {
        *f = value;
    } else if (value.empty()) {
        m.fields.erase(name);
    } else {
        m.fields[name] = value;
    }
}

}  // namespace lithoscan::cat
