//! Reading and writing mesh files (OBJ, OFF, PLY, STL), chosen by file extension.
