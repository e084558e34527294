from setuptools import find_packages, setup

package_name = "fault_detector_node"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["model/*.json"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="drivetrain-twin maintainers",
    maintainer_email="maintainers@drivetrain-twin.dev",
    description="Sideband and phase-space gear fault diagnostics on accelerometer streams.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["fault_detector_node = fault_detector_node.node:main",
                                      "replay_bag = fault_detector_node.replay:main"]},
)
