// lithoscan-cli convert IN OUT: between the formats of core/io (mesh_io.h), by extension.
#include <iostream>
#include <string>

#include "cli/command.h"
#include "io/mesh_io.h"

namespace lithoscan::cli {

void addConvertCommand(CLI::App& root) {
    struct Options {
        std::string in, out;
        bool ascii = false, bigEndian = false;
        int precision = 9;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = root.add_subcommand("convert", "Convert a point cloud or mesh between PLY, XYZ/TXT/CSV, OFF, OBJ, STL, PCD and OM");
    cmd->add_option("IN", opt->in, "Input file")->required()->check(CLI::ExistingFile);
    cmd->add_option("OUT", opt->out, "Output file; its extension picks the format")->required();
    cmd->add_flag("--ascii", opt->ascii, "Write text where the format has both (PLY, STL, PCD)");
    cmd->add_flag("--big-endian", opt->bigEndian, "Binary PLY in big-endian byte order");
    cmd->add_option("--precision", opt->precision, "Significant digits of numbers in text formats")
        ->check(CLI::Range(3, 17));
    cmd->callback([opt] {
        WriteOptions w;
        w.encoding = opt->ascii ? Encoding::Ascii : Encoding::Binary;
        w.endian = opt->bigEndian ? Endian::Big : Endian::Little;
        w.precision = opt->precision;
        const FileFormat from = formatFromPath(opt->in);
        const FileFormat to = formatFromPath(opt->out);
        if (formatHoldsFaces(from)) {
            const IndexedMesh mesh = readMesh(opt->in);
            writeMesh(opt->out, mesh, w);
            std::cout << "wrote " << opt->out << " (" << formatName(to) << "): " << mesh.vertices.size()
                      << " vertices";
            if (formatHoldsFaces(to)) std::cout << ", " << mesh.triangles.size() << " faces";
            std::cout << "\n";
        } else {
            const PointCloud cloud = readPointCloud(opt->in);
            writePointCloud(opt->out, cloud, w);
            std::cout << "wrote " << opt->out << " (" << formatName(to) << "): " << cloud.size() << " points\n";
        }
    });
}

}  // namespace lithoscan::cli
