#version 330

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(0.25, 0.5, 1.0, 1.0);
}

