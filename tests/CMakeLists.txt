# tests/unit/<component>: unit tests of the algorithm libraries (no DDS unless the component is DDS).
# tests/contract: each service started as a real process and driven over DDS.
add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(contract)
